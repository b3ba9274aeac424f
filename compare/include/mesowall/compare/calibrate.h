#pragma once
/// @file calibrate.h
/// @brief Calibration of the wlc_pow matrix (SPEC §4.4): k_a and l_max/l0 fitted by least squares
/// so that the Cauchy-Born membrane of the DPD lattice follows the GOH membrane along a case's load
/// path (no particle run), plus the bounded Nelder-Mead minimiser it uses.

#include "mesowall/common/table.h"
#include "mesowall/compare/case.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Options of minimize_bounded().
struct MinimizeOptions {
  int max_evaluations = 400;  ///< objective evaluations at most
  double x_tolerance = 1e-6;  ///< stop when the simplex is this small (relative to the box)
  double f_tolerance = 1e-12; ///< ... and its values agree to this (absolute)
  double initial_step = 0.15; ///< initial simplex edge, as a fraction of each box side
};

/// Result of minimize_bounded().
struct MinimizeResult {
  std::vector<double> x; ///< best point found (inside the box)
  double f = 0.0;        ///< objective there
  int n_evaluations = 0;
  bool converged = false; ///< the tolerances were met before max_evaluations
};

/// Nelder-Mead (reflection, expansion, contraction, shrink) on the box [lower, upper]: trial
/// points are projected onto the box, so the objective is only ever evaluated inside it. A
/// non-finite objective value counts as +infinity. Deterministic.
MinimizeResult minimize_bounded(const std::function<double(const std::vector<double>&)>& f,
                                std::vector<double> x0, const std::vector<double>& lower,
                                const std::vector<double>& upper,
                                const MinimizeOptions& options = {});

/// Bounds and effort of calibrate().
struct CalibrationOptions {
  double k_a_min = 0.0;          ///< kPa
  double k_a_max = -1.0;         ///< kPa; negative: 20 mu0
  double l_max_ratio_min = 1.3;  ///< l_max / l0
  double l_max_ratio_max = 10.0; ///< l_max / l0
  int grid = 6;                  ///< coarse grid points per parameter before Nelder-Mead
  int max_evaluations = 150;     ///< Nelder-Mead objective evaluations at most
};

/// What calibrate() found. Errors are max relative differences over the load path and the
/// quantities of the case (stretches; forces relative to their range), of the Cauchy-Born membrane
/// against the GOH membrane.
struct CalibrationResult {
  double k_a_initial = 0.0;         ///< the case's k_a (kPa; default resolved)
  double l_max_ratio_initial = 0.0; ///< the case's l_max / l0
  double k_a = 0.0;                 ///< fitted (kPa)
  double l_max_ratio = 0.0;         ///< fitted
  double error_initial = 0.0;       ///< max error with the case's parameters (model form)
  double error_calibrated = 0.0;    ///< max error with the fitted parameters
  double rms_initial = 0.0;         ///< root-mean-square error, case's parameters
  double rms_calibrated = 0.0;      ///< root-mean-square error, fitted parameters
  int n_evaluations = 0;            ///< membrane sweeps evaluated
  double wall_seconds = 0.0;
  Table goh;           ///< the GOH membrane along the load path
  Table cb_initial;    ///< the Cauchy-Born membrane, case's parameters
  Table cb_calibrated; ///< the Cauchy-Born membrane, fitted parameters
  /// One line per parameter and error, for the program's output.
  std::string summary() const;
};

/// Fits k_a and l_max/l0 of a wlc_pow case (throws std::invalid_argument for another matrix
/// model) by least squares of the relative differences between the Cauchy-Born and the GOH
/// membrane at every load of the case: coarse grid, then bounded Nelder-Mead from the best point.
CalibrationResult calibrate(const Case& c, const CalibrationOptions& options = {});

/// Writes the numbers of a calibration as a one-row CSV (k_a_initial, l_max_ratio_initial, k_a,
/// l_max_ratio, error_initial, error_calibrated, rms_initial, rms_calibrated, n_evaluations,
/// wall_s), read back by the report.
void write_calibration_csv(const CalibrationResult& r, const std::string& path);

/// The case with the fitted k_a and l_max_ratio (name suffixed "_calibrated").
Case calibrated_case(const Case& c, const CalibrationResult& r);

/// Writes a copy of the case file `c.file` to `path` with the entries k_a and l_max_ratio (in its
/// dpd subsection) set to the fitted values, everything else verbatim; the entries are added to
/// the subsection if the file did not set them. Written atomically (tmp + rename).
void write_calibrated_case_file(const Case& c, const CalibrationResult& r, const std::string& path);

} // namespace mesowall::compare
