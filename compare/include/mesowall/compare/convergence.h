#pragma once
/// @file convergence.h
/// @brief Convergence studies (issue 4 §4): errors of a model against its reference along a load
/// path, the observed order fitted by least squares over refinement levels, and a
/// ConvergenceTable-like text table (deal.II's layout: value columns plus reduction rates).

#include "mesowall/common/table.h"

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

} // namespace mesowall::compare
