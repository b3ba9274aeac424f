#pragma once
/// @file peel_case.h
/// @brief Peel (delamination) case files (geometry/kind = peel; paper figures 6-8, table 4):
/// parser with file:line:entry errors, the run of one case (every seed, the ensemble mean, snapshots,
/// summary.json, plots) and the peel section of the verification report.
///
/// A case file holds one variant (e.g. alpha = 30 deg of figure 7); the `figures` entry lists the
/// comparisons it belongs to (fig7, fig8a, fig8b; the baseline is in all three), the `label`
/// names the variant. Its entries: parameters/peel_parameters.h.

#include "mesowall/dpd/peel/peel.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// One peel case: the identification of the variant and the full dpd::PeelConfig.
struct PeelCase {
  std::string name;        ///< output folder name
  std::string description; ///< one line for the report
  /// Comparison groups the variant belongs to ("fig7", "fig8a", "fig8b"): the table-4 baseline
  /// at 30 deg is in all three (the paper replots it in figure 8).
  std::vector<std::string> figures = {"fig7"};
  std::string label; ///< variant name in that group's legend
  std::string file;  ///< the file it was read from
  dpd::PeelConfig config;

  /// Every entry at its declared default.
  PeelCase();
};

/// True for a .prm file whose content is a peel case (geometry/kind = peel), whatever its name.
bool is_peel_case_file(const std::string& path);

/// Parses and validates a peel case file; throws CaseError ("<file>:<line>: entry '<name>': ...").
PeelCase parse_peel_case_file(const std::string& path);
/// Same from text; file_name is used in the messages only.
PeelCase parse_peel_case_string(const std::string& text, const std::string& file_name = "<string>");
/// A documented peel case file with every entry at its default.
std::string peel_case_template();

/// The quick form of a peel case (PeelCaseOptions::quick): seeds, patch (mm), grip travel (mm).
inline constexpr std::size_t quick_peel_seeds = 2;
inline constexpr double quick_peel_width = 5.0;
inline constexpr double quick_peel_length = 5.0;
inline constexpr double quick_peel_travel = 2.0;

/// Options of a peel case run.
struct PeelCaseOptions {
  std::string out_dir = "results"; ///< writes out_dir/<case name>/
  /// Quick form (verify --quick): quick_peel_seeds seeds on a quick_peel_width x
  /// quick_peel_length patch at the case's resolution and drive, first quick_peel_travel mm of
  /// grip travel (~4 s CPU per seed instead of ~55 s for a full table-4 seed).
  bool quick = false;
  bool plots = true;               ///< run compare/plots/plot_peel.py on the case folder
  std::function<void(const std::string&)> progress;
};

/// What a peel case run wrote and measured.
struct PeelCaseRun {
  std::string output_dir;
  dpd::PeelResult result;
  double steady_force = 0.0;         ///< ensemble-mean peel force per width, steady part (mN/mm)
  double steady_force_sd = 0.0;      ///< standard deviation of the per-seed steady forces
  double energy_balance_force = 0.0; ///< G/2 of the ensemble-mean toughness (mN/mm)
  double max_audit_error = 0.0;      ///< largest |audit residual| / drive work over the seeds
};

/// Runs every seed of a peel case (config.n_threads at a time) and writes into
/// out_dir/<name>/: peel_seed<s>.csv per seed, peel.csv (the ensemble mean), summary.json,
/// snapshots/ (VTU series per seed and positions CSVs), and, with plots, peel_force.png and
/// peel_strip.png. Columns of the CSVs: see dpd::PeelRun::table.
PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& options = {});

/// Steady part of a peel curve: rows whose delamination length lies in the middle of the strip,
/// [a0 + 0.2 L, a0 + 0.8 L] with a0 the first and L the span of the table's delamination lengths.
double steady_peel_force(const mesowall::Table& table);

/// Markdown body (no heading; the report adds "## Peel tests") of the peel section of the
/// verification report, from the case folders
/// in dir (summary.json written by run_peel_case): per figure and variant the ensemble-mean
/// steady peel force with its seed-to-seed spread, the energy-balance value G/2, the energy-audit
/// error, the wall times, the figures' claims (30 deg above 60 deg; doubled k_mm raises the
/// force) checked on the ensemble means, and the plot files. Cases whose folder is missing are
/// listed as not run. This is the function the report calls.
std::string peel_report_section(const std::string& dir, const std::vector<PeelCase>& cases);

/// For `mesowall verify`: runs every peel case of case_dir into out_dir (PeelCaseOptions::quick
/// as given; a failing case is reported on `progress` and counted in *n_failed) and returns
/// peel_report_section(out_dir, cases), to be appended to out_dir/report.md.
std::string run_peel_cases_for_report(const std::string& case_dir, const std::string& out_dir,
                                      bool quick,
                                      const std::function<void(const std::string&)>& progress,
                                      int* n_failed = nullptr);

/// Reads every peel case (is_peel_case_file) of a case directory (sorted by name); throws CaseError on the first bad
/// file.
std::vector<PeelCase> all_peel_cases(const std::string& case_dir);

} // namespace mesowall::compare
