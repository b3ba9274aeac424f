/// @file cli.cc
/// @brief The command line of the mesowall program: parsed into CommandOptions and handed to the
/// sub-commands of pipeline/commands.h.

#include "mesowall/compare/app/cli.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/peel_case.h"
#include "mesowall/compare/pipeline/commands.h"
#include "mesowall/compare/sweep.h"

#include <algorithm>
#include <iostream>
#include <sstream>

namespace mesowall::compare {

namespace {

/// An integer option's value within [lo, hi].
int integer_option(const std::string& option, const std::string& v, int lo, int hi) {
  int x = 0;
  try {
    x = std::stoi(v);
  } catch (...) {
    throw UsageError(option + " needs an integer (got '" + v + "')");
  }
  if (x < lo || x > hi)
    throw UsageError(option + " must be between " + std::to_string(lo) + " and " +
                     std::to_string(hi));
  return x;
}

/// --model M[,M...] (and further models as separate words: --model dpd membrane).
void parse_models(const std::vector<std::string>& a, std::size_t& i, const std::string& value,
                  std::vector<Model>& models) {
  auto add = [&](const std::string& m) {
    try {
      models.push_back(model_from_string(m));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  };
  std::stringstream list(value);
  for (std::string m; std::getline(list, m, ',');)
    add(m);
  while (i + 1 < a.size() && a[i + 1].rfind("--", 0) != 0 &&
         a[i + 1].find(".prm") == std::string::npos)
    add(a[++i]);
}

CommandOptions parse_args(const std::vector<std::string>& a, std::size_t first,
                          const std::vector<std::string>& allowed) {
  CommandOptions r;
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
      const std::string v = next(i, s);
      parse_models(a, i, v, r.models);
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
      r.levels = integer_option(s, next(i, s), 2, 6);
    } else if (s == "--threads") {
      allow(s);
      r.threads = integer_option(s, next(i, s), 1, 64);
    } else if (s == "--update-readme") {
      allow(s);
      r.update_readme = next(i, s);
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

} // namespace

std::string usage() {
  return std::string(R"(usage: mesowall <command> [options]

commands:
  run CASE.prm [--model M[,M...]] [--out DIR]
      run the models of one case (default: every model the case names; M is one of
      dpd, membrane, thickwall, fe, cauchy_born) and write DIR/<case>/<model>.csv and
      DIR/<case>/summary.json (DIR default: results)
  verify [--quick] [--out DIR] [--cases DIR] [--model M,...] [--threads N] [--levels N]
         [--update-readme FILE.md]
      run every case in the case directory (default ./cases) at the paper's resolution, N
      models at a time (default 2; the FE on the main thread), one progress line per case
      and model, then the plots, DIR/report.md and DIR/results_table.md (with
      --update-readme also copied between the lines <!-- results:begin --> and
      <!-- results:end --> of FILE.md). Without --quick also the refinement and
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
)") + sweep_usage() +
         std::string(R"(  template [peel]
      print a case file (tube or sheet; peel: a peel case) with every entry at its default
  --help
      this text

exit codes: 0 success, 1 a case file or a model failed, 2 bad arguments
)");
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
      return run_command(parse_args(args, 1, {"--model", "--out", "--quick"}), out);
    if (cmd == "verify")
      return verify_command(parse_args(args, 1,
                                       {"--quick", "--out", "--cases", "--model", "--threads",
                                        "--levels", "--update-readme"}),
                            out, err);
    if (cmd == "convergence")
      return convergence_command(parse_args(args, 1, {"--model", "--levels", "--out", "--threads"}),
                                 out, err);
    if (cmd == "calibrate")
      return calibrate_command(parse_args(args, 1, {"--out", "--write-case"}), out);
    if (cmd == "sweep")
      return sweep_command(args, out, err);
    if (cmd == "template") {
      if (args.size() > 2 || (args.size() == 2 && args[1] != "peel"))
        throw UsageError("template takes no argument, or 'peel'");
      out << (args.size() == 2 ? peel_case_template() : case_template());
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
