/// @file cli.cc
/// @brief Sub-commands of the mesowall program.

#include "mesowall/compare/cli.h"

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/convergence.h"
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
  int levels = 3;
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

int cmd_verify(const Args& a, std::ostream& out, std::ostream& err) {
  if (!a.positional.empty())
    throw UsageError("verify takes no case file (it runs every case in the case directory)");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = a.cases.empty() ? default_cases_dir() : a.cases;
  const std::vector<Case> cases = all_cases(dir);
  out << "verify" << (a.quick ? " --quick" : "") << ": " << cases.size() << " cases from " << dir
      << " -> " << a.out << std::endl;
  int n_failed = 0;
  std::vector<std::pair<std::string, double>> times;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    RunOptions o;
    o.out_dir = a.out;
    o.models = a.models;
    o.quick = a.quick;
    o.progress = [&](const std::string& s) {
      out << "[" << std::setw(2) << k + 1 << "/" << cases.size() << " " << std::setw(8)
          << elapsed(t0) << "] " << s << std::endl;
    };
    try {
      const CaseRun run = run_case(cases[k], o);
      for (const auto& r : run.runs)
        n_failed += r.status == "failed";
      times.emplace_back(cases[k].name, run.wall_seconds);
    } catch (const std::exception& e) {
      err << "mesowall verify: case " << cases[k].name << ": " << e.what() << std::endl;
      ++n_failed;
    }
  }
  if (!a.quick)
    out << "verify: convergence studies are run by `mesowall convergence CASE.prm`" << std::endl;
  // The report of "analysis": figures and report.md from the CSVs.
  try {
    ReportData data = collect_results(a.out, cases);
    data.total_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!make_plots(a.out))
      err << "mesowall verify: plots were not made (see above); the report has no figures"
          << std::endl;
    write_report(a.out, data);
    out << "report: " << (fs::path(a.out) / "report.md").string() << std::endl;
  } catch (const std::exception& e) {
    err << "mesowall verify: report skipped: " << e.what() << std::endl;
  }
  out << "verify: " << cases.size() << " cases, " << n_failed << " failed model runs, "
      << elapsed(t0) << std::endl;
  return n_failed ? 1 : 0;
}

/// Refinement study of one case: DPD against the GOH membrane (or the case's reference) over
/// DPD refinement levels, and (tubes) FE against the thick wall over FE refinement levels.
int cmd_convergence(const Args& a, std::ostream& out) {
  const Case c = single_case(a, "convergence");
  const auto quantities = compared_quantities(c);
  std::vector<Model> models = a.models.empty() ? std::vector<Model>{Model::dpd} : a.models;
  fs::create_directories(a.out);
  for (Model m : models) {
    if (m != Model::dpd && m != Model::fe)
      throw UsageError("convergence studies exist for --model dpd and fe only");
    if (m == Model::fe && !c.is_tube())
      continue;
    const Model ref_model =
        m == Model::fe
            ? Model::thickwall
            : (c.dpd.matrix_model == dpd::MatrixConfig::Model::wlc_pow ? Model::cauchy_born
                                                                       : Model::membrane);
    const ModelResult ref = run_model(c, ref_model);
    if (!ref.ok())
      throw std::runtime_error("reference " + to_string(ref_model) + " failed: " + ref.message);
    ConvergenceStudy study;
    study.name = c.name + " " + to_string(m) + " vs " + to_string(ref_model);
    study.size_label = m == Model::dpd ? "particles" : "dofs";
    for (int level = 0; level < a.levels; ++level) {
      Case cl = c;
      if (m == Model::dpd)
        cl.dpd.refinement = level;
      else
        cl.continuum.fe_refinement = level;
      const ModelResult r = run_model(cl, m);
      out << "  " << to_string(m) << " level " << level << ": " << r.status << ", " << std::fixed
          << std::setprecision(2) << r.wall_seconds << " s" << std::endl;
      if (!r.ok())
        break;
      ConvergenceLevel lv;
      lv.level = level;
      lv.h = m == Model::dpd
                 ? c.dpd.l0 / (1 << level)
                 : c.geometry.thickness / (c.continuum.fe_n_radial_cells * (1 << level));
      lv.n_unknowns = m == Model::dpd ? r.n_particles : r.n_dofs;
      lv.wall_seconds = r.wall_seconds;
      for (const auto& [q, by_range] : quantities)
        lv.errors[q] =
            max_error(r.table, ref.table, q, by_range ? ErrorNorm::range : ErrorNorm::relative);
      study.levels.push_back(lv);
    }
    out << study.text_table() << std::endl;
    if (study.levels.size() >= 2) {
      const fs::path csv =
          fs::path(a.out) / ("convergence_" + c.name + "_" + to_string(m) + ".csv");
      study.to_table().write_csv(csv.string());
      out << "wrote " << csv.string() << std::endl;
    }
  }
  return 0;
}

int cmd_calibrate(const Args& a, std::ostream& out) {
  const Case c = single_case(a, "calibrate");
  const CalibrationResult r = calibrate(c);
  out << r.summary() << std::endl;
  const fs::path dir = fs::path(a.out) / c.name;
  fs::create_directories(dir);
  write_calibration_csv(r, (dir / "calibration.csv").string());
  out << "wrote " << (dir / "calibration.csv").string() << std::endl;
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
  verify [--quick] [--out DIR] [--cases DIR] [--model M,...]
      run every case in the case directory (default ./cases), one progress line per case
      and model, then the plots and DIR/report.md
  convergence CASE.prm [--model dpd|fe] [--levels N] [--out DIR]
      refinement study: DPD against its membrane reference over N refinement levels
      (each about 4x the particles), FE against the thick wall; fitted orders;
      DIR/convergence_<case>_<model>.csv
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
      return cmd_run(parse_args(args, 1, {"--model", "--out"}), out);
    if (cmd == "verify")
      return cmd_verify(parse_args(args, 1, {"--quick", "--out", "--cases", "--model"}), out, err);
    if (cmd == "convergence")
      return cmd_convergence(parse_args(args, 1, {"--model", "--levels", "--out"}), out);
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
