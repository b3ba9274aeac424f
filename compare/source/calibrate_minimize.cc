/// @file calibrate_minimize.cc
/// @brief Bounded Nelder-Mead minimiser used by the calibration.

#include "mesowall/compare/calibrate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mesowall::compare {

namespace {

using Point = std::vector<double>;

Point project(Point x, const Point& lo, const Point& hi) {
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::clamp(x[i], lo[i], hi[i]);
  return x;
}

Point combine(const Point& a, const Point& b, double t) { // a + t (b - a)
  Point r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    r[i] = a[i] + t * (b[i] - a[i]);
  return r;
}

} // namespace

MinimizeResult minimize_bounded(const std::function<double(const std::vector<double>&)>& f,
                                std::vector<double> x0, const std::vector<double>& lower,
                                const std::vector<double>& upper, const MinimizeOptions& options) {
  const std::size_t n = x0.size();
  if (n == 0 || lower.size() != n || upper.size() != n)
    throw std::invalid_argument("minimize_bounded: x0, lower and upper must have the same size");
  for (std::size_t i = 0; i < n; ++i)
    if (!(lower[i] <= upper[i]))
      throw std::invalid_argument("minimize_bounded: lower bound above upper bound");

  MinimizeResult res;
  auto eval = [&](const Point& x) {
    ++res.n_evaluations;
    const double v = f(x);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };

  std::vector<Point> simplex{project(x0, lower, upper)};
  for (std::size_t i = 0; i < n; ++i) {
    Point p = simplex[0];
    const double step = options.initial_step * (upper[i] - lower[i]);
    p[i] += step;
    if (p[i] > upper[i])
      p[i] = simplex[0][i] - step;
    simplex.push_back(project(p, lower, upper));
  }
  std::vector<double> fv;
  for (const auto& p : simplex)
    fv.push_back(eval(p));

  std::vector<std::size_t> order(n + 1);
  while (res.n_evaluations < options.max_evaluations) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return fv[a] < fv[b]; });
    {
      std::vector<Point> s2;
      std::vector<double> f2;
      for (auto k : order) {
        s2.push_back(simplex[k]);
        f2.push_back(fv[k]);
      }
      simplex.swap(s2);
      fv.swap(f2);
    }
    // Convergence: simplex size relative to the box, and spread of values.
    double size = 0.0;
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t i = 0; i < n; ++i) {
        const double w = upper[i] - lower[i];
        size = std::max(size, std::abs(simplex[k][i] - simplex[0][i]) / (w > 0 ? w : 1.0));
      }
    if (size < options.x_tolerance && std::abs(fv[n] - fv[0]) <= options.f_tolerance) {
      res.converged = true;
      break;
    }
    Point centroid(n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < n; ++i)
        centroid[i] += simplex[k][i] / static_cast<double>(n);

    const Point xr = project(combine(centroid, simplex[n], -1.0), lower, upper);
    const double fr = eval(xr);
    if (fr < fv[0]) {
      const Point xe = project(combine(centroid, simplex[n], -2.0), lower, upper);
      const double fe = eval(xe);
      if (fe < fr) {
        simplex[n] = xe;
        fv[n] = fe;
      } else {
        simplex[n] = xr;
        fv[n] = fr;
      }
      continue;
    }
    if (fr < fv[n - 1]) {
      simplex[n] = xr;
      fv[n] = fr;
      continue;
    }
    // Contraction (outside if the reflection improved on the worst, else inside).
    const bool outside = fr < fv[n];
    const Point xc = project(combine(centroid, outside ? xr : simplex[n], 0.5), lower, upper);
    const double fc = eval(xc);
    if (fc < (outside ? fr : fv[n])) {
      simplex[n] = xc;
      fv[n] = fc;
      continue;
    }
    // Shrink towards the best point.
    for (std::size_t k = 1; k <= n; ++k) {
      simplex[k] = combine(simplex[0], simplex[k], 0.5);
      fv[k] = eval(simplex[k]);
    }
  }
  const auto best = static_cast<std::size_t>(std::min_element(fv.begin(), fv.end()) - fv.begin());
  res.x = simplex[best];
  res.f = fv[best];
  return res;
}

} // namespace mesowall::compare
