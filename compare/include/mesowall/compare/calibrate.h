#pragma once
/// @file calibrate.h
/// @brief Calibration of the wlc_pow matrix (conventions §4.4): k_a and l_max/l0 fitted by least
/// squares so that the Cauchy-Born membrane of the DPD lattice follows the GOH membrane along a
/// case's load path (no particle run), plus the bounded Nelder-Mead minimiser it uses.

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

/// Fits k_a and l_max/l0 of a wlc_pow case so that its Cauchy-Born membrane follows `target`
/// (a table with the columns of case_membrane_table() at the case's loads) by least squares of
/// the relative differences: coarse grid, then bounded Nelder-Mead from the best point.
/// calibrate(c) is calibrate_to(c, GOH membrane of c); with a target made by a Cauchy-Born law it
/// recovers that law's parameters (tests/compare/test_calibration.cc). result.goh holds `target`.
CalibrationResult calibrate_to(const Case& c, const Table& target,
                               const CalibrationOptions& options = {});

/// The three errors of conventions §7 for one compared quantity of a case and one parameter set.
/// Every error is a max over the load path of |a − b| / |b| (forces: / range of b), with the
/// tables interpolated onto a's loads (metrics.h), as in the report's error tables.
struct ErrorBudgetRow {
  std::string parameters; ///< "paper" (the case's) or "calibrated"
  double k_a = 0.0;       ///< kPa, resolved (wlc_pow; 0 for neo_hookean)
  double l_max_ratio = 0.0;
  std::string quantity;  ///< e.g. "lambda_theta"
  bool by_range = false; ///< normalised by the reference's range (forces)
  /// DPD vs its Cauchy-Born membrane (discretization and end effects). NaN without a DPD table
  /// or if the DPD table does not cover the whole load path (a run that stopped early).
  double discretization = 0.0;
  /// Cauchy-Born vs GOH membrane: the model-form error (rounding for neo_hookean). Reported,
  /// never assumed small.
  double model_form = 0.0;
  double total = 0.0; ///< DPD vs GOH membrane. NaN without a DPD table.
};

/// The error budget of a case: computes its Cauchy-Born and GOH membrane tables (the runner's
/// output contract, as cauchy_born.csv and membrane.csv; milliseconds) and compares `dpd` (the
/// case's dpd.csv, may be null or empty) with them, one row per compared_quantities(c).
/// `cauchy_born` and `goh`, if not null, are used instead of computing those tables.
std::vector<ErrorBudgetRow> error_budget(const Case& c, const Table* dpd,
                                         const std::string& parameters = "paper",
                                         const Table* cauchy_born = nullptr,
                                         const Table* goh = nullptr);

/// Both parameter sets side by side: error_budget(c, dpd_paper, "paper") and, for a wlc_pow case
/// with a calibration (`cal`, or calibrate(c) if null), error_budget(calibrated_case(c, *cal),
/// dpd_calibrated, "calibrated") against the same GOH membrane. dpd tables may be null.
std::vector<ErrorBudgetRow>
error_budget_paper_and_calibrated(const Case& c, const Table* dpd_paper,
                                  const Table* dpd_calibrated,
                                  const CalibrationResult* cal = nullptr);

/// Writes what `mesowall calibrate` produces into dir (created): calibration.csv
/// (write_calibration_csv), cauchy_born_calibrated.csv (the calibrated case's Cauchy-Born membrane,
/// output contract, read by the report's decomposition) and error_budget.csv (the rows of
/// error_budget_paper_and_calibrated() without DPD tables unless dir holds dpd.csv /
/// dpd_calibrated.csv; columns parameters (0 paper, 1 calibrated), quantity_index (into
/// compared_quantities(c)), by_range, k_a, l_max_ratio, discretization, model_form, total).
/// Returns the files written.
std::vector<std::string> write_calibration_outputs(const Case& c, const CalibrationResult& r,
                                                   const std::string& dir);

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
