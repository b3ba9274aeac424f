#pragma once
/// @file root_finding.h
/// @brief Robust scalar root finding for the semi-analytic references: bracket expansion from a
/// starting point (first sign change) followed by Brent's method, tolerant of FibreOverflowError.

#include <functional>
#include <string>

namespace mesowall::continuum {

/// Controls of solve_increasing().
struct RootOptions {
  double x_tol_rel = 1e-14;       ///< relative tolerance on x
  double initial_log_step = 0.02; ///< first bracket step, in ln x
  double max_log_step = 0.1;      ///< largest bracket step (steps double up to it)
  double x_min = 1e-3;            ///< search domain (x > 0)
  double x_max = 1e3;
  int max_iterations = 300; ///< bracket steps plus Brent iterations
};

/// Root x of g on (x_min, x_max) for g increasing near its first root as seen from x0: walks from
/// x0 in the direction in which g changes sign (up if g(x0) < 0, down if g(x0) > 0) with
/// geometrically growing steps until the sign changes, then refines with Brent's method to
/// |Δx| ≤ x_tol_rel |x|. A std::overflow_error thrown by g (FibreOverflowError, or a law's own
/// "beyond its range" error) and an infinite value count as "beyond the root" in the walk
/// direction; converging onto such a jump instead of a root throws. At x0 itself (no known
/// direction) an overflow or infinite value is (re)thrown as std::overflow_error, so that an outer
/// solve treats its trial state as out of range. Throws std::runtime_error
/// naming `what` if no sign change is found. `n_evaluations` (if given) is increased by the number
/// of calls of g.
double solve_increasing(const std::function<double(double)>& g, double x0, const std::string& what,
                        const RootOptions& options = RootOptions(), int* n_evaluations = nullptr);

} // namespace mesowall::continuum
