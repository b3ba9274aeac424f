#pragma once
/// @file commands.h
/// @brief The sub-commands of the mesowall program (run, verify, convergence, calibrate), fed by
/// the argument parsing of app/cli.h. Each prints progress to `out`, errors to `err`, and
/// returns the exit code (0 success, 1 a model or input failed); a bad command line throws
/// UsageError (exit code 2).

#include "mesowall/compare/case.h"

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace mesowall::compare {

/// A bad command line (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The parsed command line of a sub-command.
struct CommandOptions {
  std::vector<std::string> positional; ///< case files
  std::vector<Model> models;           ///< --model (empty: the cases' models)
  std::string out = "results";         ///< --out
  std::string cases;                   ///< --cases (empty: default_cases_dir())
  std::string write_case;              ///< calibrate --write-case
  std::string update_readme;           ///< verify --update-readme: the file to update
  bool quick = false;                  ///< --quick
  int levels = 4;                      ///< --levels (DPD refinement levels)
  int threads = 2;                     ///< --threads
};

/// `mesowall run CASE.prm`: every model of one case (or a peel case) into DIR/<case>/.
int run_command(const CommandOptions& o, std::ostream& out);

/// `mesowall verify`: every case of the case directory, the studies (without --quick), the
/// peel cases, the plots, DIR/report.md and DIR/results_table.md (pipeline/verify.cc).
int verify_command(const CommandOptions& o, std::ostream& out, std::ostream& err);

/// `mesowall convergence CASE.prm`: the refinement studies of one case.
int convergence_command(const CommandOptions& o, std::ostream& out, std::ostream& err);

/// `mesowall calibrate CASE.prm`: k_a and l_max/l0 of a wlc_pow case fitted to the GOH membrane.
int calibrate_command(const CommandOptions& o, std::ostream& out);

/// The directory with the case files used by `verify`: --cases DIR, else $MESOWALL_CASES, else
/// ./cases, else the source tree's cases/.
std::string default_cases_dir();

} // namespace mesowall::compare
