#pragma once
/// @file convergence.h
/// @brief Convergence studies (issue 4 §4): errors of a model against its reference along a load
/// path, the observed order fitted by least squares over refinement levels, and a
/// ConvergenceTable-like text table (deal.II's layout: value columns plus reduction rates).

#include "mesowall/common/table.h"
#include "mesowall/compare/pipeline/case_run.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Least-squares fit error ≈ C h^p (a straight line through (log h, log error)).
struct OrderFit {
  double order = 0.0;     ///< p
  double constant = 0.0;  ///< C
  double r_squared = 0.0; ///< coefficient of determination of the log-log line
  int n_points = 0;       ///< points used (errors <= 0 are skipped)
};

/// Fits error ≈ C h^p by linear least squares on (log h, log error); points with a non-positive
/// or non-finite error or size are skipped. Throws std::invalid_argument with fewer than 2 points.
OrderFit fit_order(const std::vector<double>& h, const std::vector<double>& error);

/// Pairwise observed orders log(e_{i-1}/e_i) / log(h_{i-1}/h_i) (first entry NaN).
std::vector<double> pairwise_orders(const std::vector<double>& h, const std::vector<double>& error);

/// Linear interpolation of column `column` of `table` at load `load` (first column = load;
/// loads must be increasing). Outside the range: NaN.
double interpolate_column(const Table& table, const std::string& column, double load);

/// How a difference is normalised in max_error().
enum class ErrorNorm {
  relative, ///< |a − b| / |b| (stretches, diameters)
  range     ///< |a − b| / (max b − min b) over the load path (forces that pass through zero)
};

/// Largest normalised difference of `column` between `model` and `reference` over the loads of
/// `model` (reference interpolated onto them; loads outside the reference's range are skipped).
/// Both tables have the load as their first column, in the same unit. NaN if nothing compares.
double max_error(const Table& model, const Table& reference, const std::string& column,
                 ErrorNorm norm = ErrorNorm::relative);

/// One refinement level of a study.
struct ConvergenceLevel {
  int level = 0;             ///< refinement level (GeometryConfig::refinement, FE refinement)
  double h = 0.0;            ///< characteristic size: DPD matrix l0, FE cell size (mm)
  long n_unknowns = 0;       ///< particles (DPD) or DoFs (FE)
  double wall_seconds = 0.0; ///< solve time of this level
  std::map<std::string, double> errors; ///< per quantity (e.g. "lambda_theta"): max error
};

/// A study: levels in order of refinement and the fitted order for each quantity.
struct ConvergenceStudy {
  std::string name;       ///< e.g. "tube_alpha30_neo_hookean dpd vs membrane"
  std::string size_label; ///< "particles" or "dofs"
  std::vector<ConvergenceLevel> levels;

  /// Quantities present in every level (in the order of the first level).
  std::vector<std::string> quantities() const;
  /// Fitted order in h of one quantity.
  OrderFit fit(const std::string& quantity) const;
  /// ConvergenceTable-like text: level, h, n, time, then per quantity its error and the pairwise
  /// rate, and a last line with the least-squares order.
  std::string text_table() const;
  /// The same as a Table (columns level, h_mm, n, wall_s, error_<q>...) for CSV and the plots.
  Table to_table() const;
};

/// One point of a work-precision diagram: what an error level costs in wall time.
struct WorkPoint {
  std::string series;    ///< e.g. "DPD particles", "DPD tolerance", "FE Q2 refinement"
  std::string parameter; ///< the parameter varied along the series ("level", "tol", ...)
  double value = 0.0;    ///< its value
  long n_unknowns = 0;   ///< particles or DoFs
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0; ///< CPU time of the (single-threaded) run: its idle-core wall time
  double error = 0.0;       ///< max over the compared quantities of the max error along the path
};

/// Writes points as CSV (series,parameter,value,n,wall_s,cpu_s,error) for
/// plot_work_precision.py.
void write_work_precision_csv(const std::vector<WorkPoint>& points, const std::string& path);
/// Reads such a CSV back (throws std::runtime_error if unreadable).
std::vector<WorkPoint> read_work_precision_csv(const std::string& path);

/// What a refinement / work-precision study of one case varies.
struct StudyOptions {
  int dpd_levels = 4; ///< DPD levels, each about 4x the particles
  int fe_levels = 3;  ///< FE refinement levels (0, 1, ...) of degree 1
  /// FE levels of degree >= 2 (each level costs about 8x the previous; Q2 level 2 of a tube is
  /// minutes); negative: fe_levels.
  int fe_levels_high_degree = -1;
  std::vector<int> fe_degrees{2};     ///< FE degrees studied (work precision: {1, 2})
  std::vector<double> dpd_tolerances; ///< DPD force tolerances (work precision), at level 0
  bool dpd = true, fe = true;         ///< which studies
};

/// The case variants a study runs, the reference runs it compares against, and how to read the
/// results back. Build with plan_study(), run every variant (e.g. with run_cases() together with
/// other work, so that both cores are busy), then call assemble_study().
struct StudyPlan {
  Case base;
  StudyOptions options;
  /// Variants in run order; each runs the models in its `models` (one of dpd, fe) plus the
  /// references (membrane, thickwall, cauchy_born) that the comparisons need.
  std::vector<Case> variants;
  /// Which variant is which: "dpd_level", "dpd_tol", "fe_q<degree>_level", with its value.
  struct Entry {
    std::string kind;
    int degree = 0;
    double value = 0.0;
    int level = 0;
    double h = 0.0;
  };
  std::vector<Entry> entries; ///< one per variant
};

/// The level offset of a DPD study: the coarsest level has l0 · 2^shift (shift >= 0) so that it
/// has at most about 150 matrix particles; levels at and above `shift` use the case's l0 with
/// refinement level − shift (level `shift` is the case itself, and reuses its run in verify).
int dpd_coarsening_shift(const Case& c);

/// The variants of the DPD and FE refinement studies (and the work-precision series) of a case.
/// DPD levels compare against the DPD's continuum limit (Cauchy-Born membrane for wlc_pow, GOH
/// membrane for neo_hookean); FE levels against the thick wall (tubes) or the GOH membrane
/// (sheets, whose homogeneous deformation the membrane solves exactly).
StudyPlan plan_study(const Case& c, const StudyOptions& options);

/// Results of a study: the DPD and FE convergence studies (per degree) and the work-precision
/// points.
struct StudyResult {
  std::vector<ConvergenceStudy> studies; ///< "dpd", "fe_q2", ...
  std::vector<std::string> study_keys;   ///< "dpd", "fe_q1", "fe_q2" (file name parts)
  std::vector<WorkPoint> work_precision;
  std::vector<std::string> failures; ///< variants that failed (message), left out of the fits
};

/// Builds the studies from the runs of plan.variants (same order).
StudyResult assemble_study(const StudyPlan& plan, const std::vector<CaseRun>& runs);

/// Writes DIR/convergence_<case>_<key>.csv for each study, DIR/work_precision_<case>.csv and,
/// if runs failed, DIR/convergence_<case>_failed.txt (one "variant: message" per line; removed
/// when none failed). Returns the paths written.
std::vector<std::string> write_study(const std::string& dir, const Case& c, const StudyResult& r);

} // namespace mesowall::compare
