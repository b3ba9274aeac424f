/// @file metrics.cc
/// @brief Max absolute / relative differences of common columns, interpolated on the load.

#include "mesowall/compare/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mesowall::compare {

const QuantityDifference* TableDifference::find(const std::string& q) const {
  for (const auto& d : quantities)
    if (d.quantity == q)
      return &d;
  return nullptr;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0 || !std::isfinite(xq))
    return nan;
  if (n == 1)
    return xq == x[0] ? y[0] : nan;
  const bool increasing = x[n - 1] > x[0];
  const double lo = increasing ? x[0] : x[n - 1], hi = increasing ? x[n - 1] : x[0];
  const double tol = 1e-12 * std::max(1.0, std::abs(hi - lo));
  if (xq < lo - tol || xq > hi + tol)
    return nan;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double x0 = x[i], x1 = x[i + 1];
    const bool inside =
        increasing ? (xq >= x0 - tol && xq <= x1 + tol) : (xq <= x0 + tol && xq >= x1 - tol);
    if (!inside)
      continue;
    if (x1 == x0)
      return y[i];
    const double t = std::clamp((xq - x0) / (x1 - x0), 0.0, 1.0);
    return y[i] + t * (y[i + 1] - y[i]);
  }
  return nan;
}

TableDifference compare_tables(const Table& a, const Table& b,
                               const std::vector<std::string>& ignore, double rel_floor) {
  if (a.columns.empty())
    throw std::invalid_argument("compare_tables: first table has no columns");
  TableDifference out;
  out.load_column = a.columns[0];
  const int lb = b.find(out.load_column);
  if (lb < 0)
    throw std::invalid_argument("compare_tables: reference has no load column '" + out.load_column +
                                "'");
  // Reference rows with a finite load, sorted by load (interpolation needs a monotone x).
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < b.rows.size(); ++r)
    if (std::isfinite(b.rows[r][static_cast<std::size_t>(lb)]))
      order.push_back(r);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return b.rows[i][static_cast<std::size_t>(lb)] < b.rows[j][static_cast<std::size_t>(lb)];
  });
  if (order.empty())
    return out;
  out.load_min = b.rows[order.front()][static_cast<std::size_t>(lb)];
  out.load_max = b.rows[order.back()][static_cast<std::size_t>(lb)];

  for (std::size_t ca = 1; ca < a.columns.size(); ++ca) {
    const std::string& q = a.columns[ca];
    if (std::find(ignore.begin(), ignore.end(), q) != ignore.end())
      continue;
    const int cb = b.find(q);
    if (cb < 0)
      continue;
    // Reference curve of this quantity: finite rows only, duplicates in x removed.
    std::vector<double> xb, yb;
    for (std::size_t r : order) {
      const double x = b.rows[r][static_cast<std::size_t>(lb)];
      const double y = b.rows[r][static_cast<std::size_t>(cb)];
      if (!std::isfinite(y))
        continue;
      if (!xb.empty() && x == xb.back()) {
        yb.back() = y;
        continue;
      }
      xb.push_back(x);
      yb.push_back(y);
    }
    QuantityDifference d;
    d.quantity = q;
    double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
    for (const auto& row : a.rows) {
      const double x = row[0], ya = row[ca];
      if (!std::isfinite(x) || !std::isfinite(ya))
        continue;
      const double yr = interpolate(xb, yb, x);
      if (!std::isfinite(yr))
        continue;
      const double e = std::abs(ya - yr);
      const double rel = e / std::max(std::abs(yr), rel_floor);
      if (d.n_points == 0 || e > d.max_abs) {
        d.max_abs = e;
        d.load_at_max_abs = x;
      }
      d.max_rel = std::max(d.max_rel, rel);
      ymin = std::min(ymin, yr);
      ymax = std::max(ymax, yr);
      ++d.n_points;
    }
    d.range = d.n_points ? ymax - ymin : 0.0;
    out.quantities.push_back(d);
  }
  return out;
}

} // namespace mesowall::compare
