/// @file root_finding.cc
/// @brief Bracket expansion plus Brent's method (see root_finding.h).

#include "mesowall/continuum/material/root_finding.h"

#include "mesowall/continuum/material/goh_material.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mesowall::continuum {

double solve_increasing(const std::function<double(double)>& g, double x0, const std::string& what,
                        const RootOptions& o, int* n_evaluations) {
  constexpr double huge = 1e100;
  int n_eval = 0;
  double overflow_sign = 1.0;
  auto eval = [&](double x) {
    ++n_eval;
    try {
      const double v = g(x);
      if (std::isnan(v)) {
        std::ostringstream os;
        os << what << ": residual is NaN at x = " << x;
        throw std::runtime_error(os.str());
      }
      return v;
    } catch (const std::overflow_error&) {
      return overflow_sign * huge;
    }
  };
  auto finish = [&](double x) {
    if (n_evaluations)
      *n_evaluations += n_eval;
    return x;
  };

  if (!(x0 > o.x_min && x0 < o.x_max))
    x0 = std::clamp(x0, 2.0 * o.x_min, 0.5 * o.x_max);
  double a = x0;
  overflow_sign = 1.0;
  double fa;
  try {
    ++n_eval;
    fa = g(a); // an overflow at the start point has no known direction: rethrown
  } catch (const std::overflow_error&) {
    if (n_evaluations)
      *n_evaluations += n_eval;
    throw;
  }
  if (std::isnan(fa))
    throw std::runtime_error(what + ": residual is NaN at the start point");
  if (std::isinf(fa)) {
    // Beyond the law's range at the start point: the caller's trial state is out of range.
    if (n_evaluations)
      *n_evaluations += n_eval;
    throw std::overflow_error(what + ": residual is infinite at the start point");
  }
  if (fa == 0.0)
    return finish(a);
  const double dir = fa < 0.0 ? 1.0 : -1.0; // walk up while g < 0
  overflow_sign = dir;
  double step = o.initial_log_step;
  double b = a, fb = fa;
  int it = 0;
  for (;; ++it) {
    if (it > o.max_iterations) {
      std::ostringstream os;
      os << what << ": no sign change found walking " << (dir > 0 ? "up" : "down") << " from " << x0
         << " (last x = " << b << ", residual " << fb << ")";
      throw std::runtime_error(os.str());
    }
    a = b;
    fa = fb;
    b = a * std::exp(dir * step);
    if (b <= o.x_min || b >= o.x_max) {
      std::ostringstream os;
      os << what << ": no sign change in (" << o.x_min << ", " << o.x_max << ") walking "
         << (dir > 0 ? "up" : "down") << " from " << x0 << " (residual " << fa << " at " << a
         << ")";
      throw std::runtime_error(os.str());
    }
    fb = eval(b);
    if (fb == 0.0)
      return finish(b);
    if ((fb > 0.0) != (fa > 0.0))
      break;
    step = std::min(2.0 * step, o.max_log_step);
  }

  // Brent's method on [a, b] with fa, fb of opposite signs. Overflowed values (±huge) make the
  // interpolation fail its safeguard, so such steps are bisections.
  double c = a, fc = fa, d = b - a, e = d;
  const double eps = std::numeric_limits<double>::epsilon();
  for (; it <= o.max_iterations; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * eps * std::abs(b) + 0.5 * o.x_tol_rel * std::abs(b);
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) {
      if (std::abs(fc) >= huge && fb != 0.0) {
        std::ostringstream os;
        os << what << ": the residual jumps from " << fb
           << " to a fibre-exponent overflow at x = " << b
           << " (the root lies beyond GohMaterial::max_exponent)";
        throw std::runtime_error(os.str());
      }
      return finish(b);
    }
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb) && std::abs(fa) < huge &&
        std::abs(fc) < huge) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0)
        q = -q;
      p = std::abs(p);
      const double min1 = 3.0 * xm * q - std::abs(tol1 * q), min2 = std::abs(e * q);
      if (2.0 * p < std::min(min1, min2)) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : (xm > 0 ? tol1 : -tol1);
    fb = eval(b);
  }
  std::ostringstream os;
  os << what << ": Brent's method did not converge (x = " << b << ", residual " << fb << ")";
  throw std::runtime_error(os.str());
}

} // namespace mesowall::continuum
