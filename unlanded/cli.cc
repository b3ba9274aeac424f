/// @file cli.cc
/// @brief Sub-commands of the mesowall program.

#include "mesowall/compare/cli.h"

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/convergence.h"
#include "mesowall/compare/peel_case.h"
#include "mesowall/compare/peel_fe.h"
#include "mesowall/compare/report.h"
#include "mesowall/compare/runner.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

/// A bad command line (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::vector<std::string> positional;
  std::vector<Model> models;
  std::string out = "results";
  std::string cases;
  std::string write_case;
  bool quick = false;
  int levels = 4;
  int threads = 2;
};

Args parse_args(const std::vector<std::string>& a, std::size_t first,
                const std::vector<std::string>& allowed) {
  Args r;
  auto allow = [&](const std::string& o) {
    if (std::find(allowed.begin(), allowed.end(), o) == allowed.end())
      throw UsageError("option " + o + " is not accepted by this command");
  };
  auto next = [&](std::size_t& i, const std::string& o) -> std::string {
    if (i + 1 >= a.size() || a[i + 1].rfind("--", 0) == 0)
      throw UsageError("option " + o + " needs a value");
    return a[++i];
  };
  for (std::size_t i = first; i < a.size(); ++i) {
    const std::string& s = a[i];
    if (s == "--model" || s == "--models") {
      allow("--model");
      std::stringstream list(next(i, s));
      std::string m;
      while (std::getline(list, m, ','))
        try {
          r.models.push_back(model_from_string(m));
        } catch (const std::invalid_argument& e) {
          throw UsageError(e.what());
        }
      // further models as separate words: --model dpd membrane
      while (i + 1 < a.size() && a[i + 1].rfind("--", 0) != 0 &&
             a[i + 1].find(".prm") == std::string::npos) {
        try {
          r.models.push_back(model_from_string(a[i + 1]));
        } catch (const std::invalid_argument& e) {
          throw UsageError(e.what());
        }
        ++i;
      }
    } else if (s == "--out") {
      allow(s);
      r.out = next(i, s);
    } else if (s == "--cases") {
      allow(s);
      r.cases = next(i, s);
    } else if (s == "--write-case") {
      allow(s);
      r.write_case = next(i, s);
    } else if (s == "--levels") {
      allow(s);
      const std::string v = next(i, s);
      try {
        r.levels = std::stoi(v);
      } catch (...) {
        throw UsageError("--levels needs an integer (got '" + v + "')");
      }
      if (r.levels < 2 || r.levels > 6)
        throw UsageError("--levels must be between 2 and 6");
    } else if (s == "--threads") {
      allow(s);
      const std::string v = next(i, s);
      try {
        r.threads = std::stoi(v);
      } catch (...) {
        throw UsageError("--threads needs an integer (got '" + v + "')");
      }
      if (r.threads < 1 || r.threads > 64)
        throw UsageError("--threads must be between 1 and 64");
    } else if (s == "--quick") {
      allow(s);
      r.quick = true;
    } else if (s.rfind("-", 0) == 0) {
      throw UsageError("unknown option " + s);
    } else {
      r.positional.push_back(s);
    }
  }
  return r;
}

std::string elapsed(std::chrono::steady_clock::time_point t0) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1)
    << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
  return o.str();
}

/// The one positional argument: a case file.
Case single_case(const Args& a, const std::string& command) {
  if (a.positional.size() != 1)
    throw UsageError(command + " needs exactly one case file (got " +
                     std::to_string(a.positional.size()) + ")");
  return parse_case_file(a.positional[0]);
}

int cmd_run(const Args& a, std::ostream& out) {
  if (a.positional.size() == 1 && is_peel_case_file(a.positional[0])) { // peel: peel_case.h
    const PeelCase pc = parse_peel_case_file(a.positional[0]);
    PeelCaseOptions po;
    po.out_dir = a.out;
    po.quick = a.quick;
    po.progress = [&](const std::string& s) { out << s << std::endl; };
    bool dpd = a.models.empty(), fe = false;
    for (Model m : a.models) {
      if (m == Model::dpd)
        dpd = true;
      else if (m == Model::fe)
        fe = true;
      else
        throw UsageError("peel cases run --model dpd and/or fe (got " + to_string(m) + ")");
    }
    if (dpd) {
      const PeelCaseRun run = run_peel_case(pc, po);
      out << "wrote " << run.output_dir << std::endl;
    }
    if (fe) {
      const auto run = run_peel_case_fe(pc, a.out, a.quick);
      out << "wrote " << a.out << "/" << pc.name << "/fe.csv, fe/ (" << run.n_dofs << " dofs, "
          << run.n_steps << " steps, " << std::fixed << std::setprecision(1) << run.wall_seconds
          << " s; steady " << std::setprecision(4) << run.steady_force << " mN/mm)" << std::endl;
    }
    return 0;
  }
  const Case c = single_case(a, "run"); // throws CaseError before anything is written
  RunOptions o;
  o.out_dir = a.out;
  o.models = a.models;
  o.progress = [&](const std::string& s) { out << s << std::endl; };
  const CaseRun run = run_case(c, o);
  out << "wrote " << run.output_dir << " (" << std::fixed << std::setprecision(2)
      << run.wall_seconds << " s)" << std::endl;
  bool failed = false;
  for (const auto& r : run.runs)
    failed = failed || r.status == "failed";
  return failed ? 1 : 0;
}

std::vector<Case> all_cases(const std::string& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir))
    throw UsageError("no case directory '" + dir + "' (use --cases DIR)");
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().extension() == ".prm" && f.path().filename().string().rfind("peel_", 0) != 0)
      files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files)
    cases.push_back(parse_case_file(f.string())); // every case checked before any run
  return cases;
}

/// One case per family for the studies of the full verify (tube two-fibre, sheet, four-fibre):
/// the first by name with the neo_hookean matrix (verifiable to discretization error, SPEC §3)
/// and a pressure or edge-force load path; else the family's first case.
std::vector<std::size_t> representative_cases(const std::vector<Case>& cases) {
  std::map<std::string, std::size_t> best;
  std::vector<std::string> order;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const std::string family = !c.is_tube() ? "sheet"
                               : c.material.layout == dpd::FibreConfig::Layout::four_fibre
                                   ? "four-fibre"
                                   : "tube";
    auto good = [](const Case& x) {
      return x.dpd.matrix_model == dpd::MatrixConfig::Model::neo_hookean &&
             x.loading.protocol != Protocol::axial_force;
    };
    auto it = best.find(family);
    if (it == best.end()) {
      best[family] = k;
      order.push_back(family);
    } else if (!good(cases[it->second]) && good(c)) {
      it->second = k;
    }
  }
  std::vector<std::size_t> out;
  for (const auto& f : order)
    out.push_back(best[f]);
  return out;
}

int cmd_verify(const Args& a, std::ostream& out, std::ostream& err) {
  if (!a.positional.empty())
    throw UsageError("verify takes no case file (it runs every case in the case directory)");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = a.cases.empty() ? default_cases_dir() : a.cases;
  const std::vector<Case> cases = all_cases(dir);
  // Peel cases are checked before anything runs as well (a malformed one stops verify here).
  const std::size_t n_peel = all_peel_cases(dir).size();
  out << "verify" << (a.quick ? " --quick" : "") << ": " << cases.size() << " cases from " << dir
      << " -> " << a.out << std::endl;
  int n_failed = 0;
  RunOptions o;
  o.out_dir = a.out;
  o.models = a.models;
  o.quick = a.quick;
  o.n_threads = a.threads;
  std::size_t n_done = 0;
  o.progress = [&](const std::string& s) {
    out << "[" << std::setw(8) << elapsed(t0) << "] " << s << std::endl;
  };
  // Full verify: the refinement and work-precision studies of one case per family run in the
  // same batch as the cases (both cores busy; runs equal to a case's are reused).
  std::vector<StudyPlan> plans;
  std::vector<Case> batch = cases;
  if (!a.quick)
    for (std::size_t k : representative_cases(cases)) {
      StudyOptions so;
      so.dpd_levels = a.levels;
      so.fe_levels = 3;             // Q1: levels 0, 1, 2
      so.fe_levels_high_degree = 2; // Q2: levels 0, 1 (level 2 costs minutes per case)
      so.fe_degrees = {1, 2};
      so.dpd_tolerances = {1e-2, 1e-4, 1e-6, cases[k].dpd.force_tolerance};
      std::sort(so.dpd_tolerances.begin(), so.dpd_tolerances.end());
      so.dpd_tolerances.erase(std::unique(so.dpd_tolerances.begin(), so.dpd_tolerances.end()),
                              so.dpd_tolerances.end());
      plans.push_back(plan_study(cases[k], so));
      batch.insert(batch.end(), plans.back().variants.begin(), plans.back().variants.end());
      out << "verify: studies of " << cases[k].name << ": " << plans.back().variants.size()
          << " variants" << std::endl;
    }
  o.n_written = static_cast<long>(cases.size());
  std::vector<CaseRun> runs;
  try {
    runs = run_cases(batch, o, [&](const CaseRun& run) {
      ++n_done;
      out << "[" << std::setw(8) << elapsed(t0) << "] done " << n_done << "/" << batch.size() << " "
          << run.c.name << ": models " << std::fixed << std::setprecision(1) << run.wall_seconds
          << " s, elapsed " << run.elapsed_seconds << " s"
          << (run.output_dir.empty() ? "" : " -> " + run.output_dir) << std::endl;
    });
  } catch (const std::exception& e) {
    err << "mesowall verify: " << e.what() << std::endl;
    ++n_failed;
  }
  for (std::size_t k = 0; k < runs.size() && k < cases.size(); ++k)
    for (const auto& r : runs[k].runs)
      if (r.status == "failed") {
        ++n_failed;
        err << "mesowall verify: " << runs[k].c.name << " " << to_string(r.model)
            << " failed: " << r.message << std::endl;
      }
  const double seconds_models =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "verify: models of " << batch.size() << " runs done in " << elapsed(t0) << " ("
      << o.n_threads << " threads)" << std::endl;
  // Studies: tables on the output, CSVs for the plots and the report.
  if (runs.size() == batch.size()) {
    std::size_t first = cases.size();
    for (const auto& plan : plans) {
      std::vector<CaseRun> part(runs.begin() + static_cast<long>(first),
                                runs.begin() + static_cast<long>(first + plan.variants.size()));
      first += plan.variants.size();
      const StudyResult r = assemble_study(plan, part);
      for (const auto& st : r.studies)
        out << st.text_table();
      for (const auto& f : r.failures)
        err << "mesowall verify: study run failed (left out of the fit): " << f << std::endl;
      for (const auto& f : write_study(a.out, plan.base, r))
        out << "wrote " << f << std::endl;
    }
  }
  // Peel tests (cases/peel_*.prm, the peel engineer's run_peel_case and report section).
  std::string peel_section;
  if (n_peel > 0 && a.models.empty()) {
    int n_peel_failed = 0;
    const auto tp = std::chrono::steady_clock::now();
    try {
      peel_section = run_peel_cases_for_report(
          dir, a.out, a.quick,
          [&](const std::string& line) {
            out << "[" << std::setw(8) << elapsed(t0) << "] " << line << std::endl;
          },
          &n_peel_failed);
    } catch (const std::exception& e) {
      err << "mesowall verify: peel cases: " << e.what() << std::endl;
      ++n_peel_failed;
    }
    n_failed += n_peel_failed;
    out << "verify: " << n_peel << " peel cases in " << elapsed(tp) << std::endl;
  }
  // The report: figures and report.md from the CSVs.
  try {
    ReportData data = collect_results(a.out, cases);
    data.peel_section = peel_section;
    data.total_seconds = seconds_models;
    std::ostringstream note;
    note << "Command: `mesowall verify" << (a.quick ? " --quick" : "") << "` with " << o.n_threads
         << " threads; models of " << cases.size() << " cases"
         << (plans.empty()
                 ? ""
                 : " and " + std::to_string(batch.size() - cases.size()) + " study variants")
         << " took " << std::fixed << std::setprecision(1) << seconds_models << " s wall.";
    data.notes.push_back(note.str());
    if (!make_plots(a.out))
      err << "mesowall verify: plots were not made (see above); the report has no figures"
          << std::endl;
    data.total_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_report(a.out, data);
    out << "report: " << (fs::path(a.out) / "report.md").string() << std::endl;
  } catch (const std::exception& e) {
    err << "mesowall verify: report skipped: " << e.what() << std::endl;
  }
  out << "verify: " << cases.size() << " cases, " << n_failed << " failed model runs, "
      << elapsed(t0) << std::endl;
  return n_failed ? 1 : 0;
}

/// Refinement studies of one case: DPD against its continuum limit over --levels levels (each
/// about 4x the particles), FE against the thick wall (sheet: the membrane) over refinements;
/// fitted orders; the runs use both cores (run_cases).
int cmd_convergence(const Args& a, std::ostream& out, std::ostream& err) {
  const Case c = single_case(a, "convergence");
  const auto t0 = std::chrono::steady_clock::now();
  StudyOptions so;
  so.dpd_levels = a.levels;
  so.fe_levels = std::min(a.levels, 3);
  so.fe_degrees = {c.continuum.fe_degree};
  so.dpd = a.models.empty();
  so.fe = a.models.empty();
  for (Model m : a.models) {
    if (m != Model::dpd && m != Model::fe)
      throw UsageError("convergence studies exist for --model dpd and fe only");
    (m == Model::dpd ? so.dpd : so.fe) = true;
  }
  const StudyPlan plan = plan_study(c, so);
  RunOptions o;
  o.write = false;
  o.n_threads = a.threads;
  o.progress = [&](const std::string& s) {
    out << "[" << std::setw(8) << elapsed(t0) << "] " << s << std::endl;
  };
  const StudyResult r = assemble_study(plan, run_cases(plan.variants, o));
  for (const auto& st : r.studies)
    out << st.text_table() << std::endl;
  for (const auto& f : r.failures)
    err << "mesowall convergence: failed (left out of the fit): " << f << std::endl;
  for (const auto& f : write_study(a.out, c, r))
    out << "wrote " << f << std::endl;
  out << "convergence: " << plan.variants.size() << " runs, " << elapsed(t0) << std::endl;
  return r.failures.empty() ? 0 : 1;
}

int cmd_calibrate(const Args& a, std::ostream& out) {
  const Case c = single_case(a, "calibrate");
  const CalibrationResult r = calibrate(c);
  out << r.summary() << std::endl;
  const fs::path dir = fs::path(a.out) / c.name;
  fs::create_directories(dir);
  // calibration.csv, cauchy_born_calibrated.csv, error_budget.csv (compare/calibrate.h)
  for (const auto& f : write_calibration_outputs(c, r, dir.string()))
    out << "wrote " << f << std::endl;
  if (!a.write_case.empty()) {
    write_calibrated_case_file(c, r, a.write_case);
    out << "wrote " << a.write_case << std::endl;
  }
  return 0;
}

} // namespace

std::string default_cases_dir() {
  if (const char* e = std::getenv("MESOWALL_CASES"))
    return e;
  if (fs::is_directory("cases"))
    return "cases";
  const fs::path src = fs::path(__FILE__).parent_path().parent_path().parent_path() / "cases";
  if (fs::is_directory(src))
    return src.string();
  return "cases";
}

std::string usage() {
  return R"(usage: mesowall <command> [options]

commands:
  run CASE.prm [--model M[,M...]] [--out DIR]
      run the models of one case (default: every model the case names; M is one of
      dpd, membrane, thickwall, fe, cauchy_born) and write DIR/<case>/<model>.csv and
      DIR/<case>/summary.json (DIR default: results)
  verify [--quick] [--out DIR] [--cases DIR] [--model M,...] [--threads N] [--levels N]
      run every case in the case directory (default ./cases) at the paper's resolution, N
      models at a time (default 2; the FE on the main thread), one progress line per case
      and model, then the plots and DIR/report.md. Without --quick also the refinement and
      work-precision studies of one case per family (tube two-fibre, sheet, four-fibre):
      DIR/convergence_<case>_<dpd|fe_q1|fe_q2>.csv, DIR/work_precision_<case>.csv
  convergence CASE.prm [--model dpd|fe] [--levels N] [--out DIR] [--threads N]
      refinement studies of one case: DPD against its continuum limit (GOH membrane for
      neo_hookean, Cauchy-Born membrane for wlc_pow) over N levels (default 4, each about
      4x the particles), FE against the thick wall (sheets: the membrane) over refinements;
      fitted orders; DIR/convergence_<case>_<model>.csv, DIR/work_precision_<case>.csv
  calibrate CASE.prm [--out DIR] [--write-case FILE.prm]
      fit k_a and l_max/l0 of a wlc_pow case to the GOH membrane (Cauchy-Born, no particle
      run); DIR/<case>/calibration.csv and optionally a calibrated copy of the case file
  template
      print a case file with every entry at its default
  --help
      this text

exit codes: 0 success, 1 a case file or a model failed, 2 bad arguments
)";
}

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty())
      throw UsageError("no command given");
    const std::string& cmd = args[0];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      out << usage();
      return 0;
    }
    if (std::find(args.begin(), args.end(), "--help") != args.end()) {
      out << usage();
      return 0;
    }
    if (cmd == "run")
      return cmd_run(parse_args(args, 1, {"--model", "--out", "--quick"}), out);
    if (cmd == "verify")
      return cmd_verify(
          parse_args(args, 1, {"--quick", "--out", "--cases", "--model", "--threads", "--levels"}),
          out, err);
    if (cmd == "convergence")
      return cmd_convergence(parse_args(args, 1, {"--model", "--levels", "--out", "--threads"}),
                             out, err);
    if (cmd == "calibrate")
      return cmd_calibrate(parse_args(args, 1, {"--out", "--write-case"}), out);
    if (cmd == "template") {
      if (args.size() != 1)
        throw UsageError("template takes no arguments");
      out << case_template();
      return 0;
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    err << "mesowall: " << e.what() << "\n\n" << usage();
    return 2;
  } catch (const CaseError& e) {
    err << "mesowall: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception& e) {
    err << "mesowall: error: " << e.what() << std::endl;
    return 1;
  }
}

} // namespace mesowall::compare
