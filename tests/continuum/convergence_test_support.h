#pragma once
/// @file convergence_test_support.h
/// @brief Test-only support of the continuum convergence studies: the observed order of a
/// sequence of errors, fitted by least squares (no dependency on compare/, whose fit the compare
/// tests check on their own).

#include <cmath>
#include <cstddef>
#include <vector>

namespace mesowall::continuum::test {

/// Least-squares slope of log(e) against log(h) (the observed order of e ~ C h^p).
inline double fitted_order(const std::vector<double>& h, const std::vector<double>& e) {
  const std::size_t n = h.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

} // namespace mesowall::continuum::test
