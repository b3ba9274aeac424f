#pragma once
/// @file metrics.h
/// @brief Differences between two models' tables along a load path (conventions §6): for every
/// column the two tables share (except the load column), the max absolute and max relative
/// difference after interpolating the second table onto the first one's loads.

#include "mesowall/common/table.h"

#include <string>
#include <vector>

namespace mesowall::compare {

/// Difference of one quantity between two tables.
struct QuantityDifference {
  std::string quantity;         ///< column name, e.g. "lambda_theta"
  double max_abs = 0.0;         ///< max_i |a_i − b(x_i)|
  double max_rel = 0.0;         ///< max_i |a_i − b(x_i)| / max(|b(x_i)|, floor)
  double load_at_max_abs = 0.0; ///< load where max_abs occurs
  double range = 0.0;           ///< max − min of the reference (b) values on the common loads
  int n_points = 0;             ///< common loads used
};

/// Differences of every common quantity of a (compared) against b (reference).
struct TableDifference {
  std::string load_column;
  double load_min = 0.0, load_max = 0.0; ///< the common load interval
  std::vector<QuantityDifference> quantities;
  /// The entry for one quantity; nullptr if absent.
  const QuantityDifference* find(const std::string& q) const;
};

/// Piecewise-linear interpolation of y(x) at xq; x must be strictly monotone (either direction).
/// Returns NaN outside [min x, max x].
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq);

/// Compares a against b (the reference) on their common load interval. The load column is the
/// first column of a (it must exist in b); the points are a's loads inside b's load range; rows
/// with a non-finite value are skipped. Relative differences divide by max(|b|, rel_floor).
/// Columns in `ignore` (e.g. "iterations", "residual") are skipped. Throws std::invalid_argument
/// if the tables share no load column.
TableDifference compare_tables(const Table& a, const Table& b,
                               const std::vector<std::string>& ignore = {"iterations", "residual"},
                               double rel_floor = 1e-12);

} // namespace mesowall::compare
