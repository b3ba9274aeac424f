#pragma once
/// @file peel_case.h
/// @brief Peel (delamination) case files (geometry/kind = peel; paper figures 6-8, table 4):
/// parser with file:line:entry errors (the run of a case: pipeline/peel_run.h; its report section:
/// report/peel_section.h).
///
/// A case file holds one variant (e.g. alpha = 30 deg of figure 7); the `figures` entry lists the
/// comparisons it belongs to (fig7, fig8a, fig8b; the baseline is in all three), the `label`
/// names the variant. Its entries are declared once in parameters/peel_parameters.h;
/// `mesowall template peel` prints them with their defaults.

#include "mesowall/dpd/peel/peel.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// The FE cohesive-zone reference of a peel case (`--model fe`, continuum/fe/fe_peel.h): its
/// mesh and grip increment (the strip, material and bonds come from the DPD entries).
struct PeelFeMesh {
  double cell_length = 0.125;  ///< cell size along the strip at refinement 0 (mm)
  int cells_through_layer = 1; ///< cells across H/2 at refinement 0
  int refinement = 0;          ///< halvings of the cells in y and z
  double grip_step = 0.02;     ///< nominal grip increment (mm)
  /// Viscous regularisation of the interface, T += η dδ/ds with s the grip displacement (kPa;
  /// 0: none): carries the steps through the snap-back at initiation.
  double viscosity = 0.0;
};

/// A measured peel force the case is compared with (its figure draws the band mean ± sd).
struct PeelExperiment {
  double force = 0.0;    ///< mean peel force per width (mN/mm); 0: no experiment
  double force_sd = 0.0; ///< its standard deviation between specimens (mN/mm)
  std::string source;    ///< citation for the legend
};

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
  PeelFeMesh fe;             ///< the FE reference's mesh (`--model fe`)
  PeelExperiment experiment; ///< measured force band, if any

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

/// Reads every peel_*.prm of a case directory (sorted by name); throws CaseError on the first bad
/// file.
std::vector<PeelCase> all_peel_cases(const std::string& case_dir);

} // namespace mesowall::compare
