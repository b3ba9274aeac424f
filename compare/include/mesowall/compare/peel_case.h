#pragma once
/// @file peel_case.h
/// @brief Peel (delamination) case files cases/peel_*.prm (paper figures 6-8, table 4): parser
/// with file:line:entry errors (the run of a case: pipeline/peel_run.h; its report section:
/// report/peel_section.h).
///
/// A case file holds one variant (e.g. alpha = 30 deg of figure 7); the `figures` entry lists the
/// comparisons it belongs to (fig7, fig8a, fig8b; the baseline is in all three), the `label`
/// names the variant. Entries (units of SPEC §1, a unit may be written after the number):
///
///     set name = peel_fig7_a30          set figures = fig7         set label = 30 deg
///     subsection geometry   width, length, thickness, l0, precrack length, fold precrack
///     subsection material   mu0, alpha, k1, k2, k_mf, fibres (two_fibre|none)
///     subsection interface  k_mm mean, k_mm sd, l_crit mean, l_crit sd, truncation
///     subsection drive      travel per step, pull velocity, drag factor, grip drag factor,
///                           release travel, end displacement, time step safety, max steps,
///                           gamma fraction, temperature
///     subsection ensemble   seeds, threads, output rows, snapshots
///
/// `mesowall template-peel` is not provided: peel_case_template() returns a documented file.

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
};

/// True for a file name of the form peel_*.prm (these are peel cases, not compare::Case files).
bool is_peel_case_file(const std::string& path);

/// Parses and validates a peel case file; throws CaseError ("<file>:<line>: entry '<name>': ...").
PeelCase parse_peel_case_file(const std::string& path);
/// Same from text; file_name is used in the messages only.
PeelCase parse_peel_case_string(const std::string& text, const std::string& file_name = "<string>");
/// A documented peel case file with every entry at its default.
std::string peel_case_template();

/// Reads every peel_*.prm of a case directory (sorted by name); throws CaseError on the first bad
/// file.
std::vector<PeelCase> all_peel_cases(const std::string& case_dir);

} // namespace mesowall::compare
