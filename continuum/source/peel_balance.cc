/// @file peel_balance.cc
/// @brief Steady T-peel energy balance with extensible membrane arms (see peel_balance.h).

#include "mesowall/continuum/peel_balance.h"

#include "mesowall/continuum/material/root_finding.h"

#include <cmath>
#include <stdexcept>

namespace mesowall::continuum {

ArmState uniaxial_arm_state(const MembraneLaw& law, double lambda) {
  if (!(lambda > 0.0))
    throw std::invalid_argument("uniaxial_arm_state: stretch must be > 0");
  ArmState s;
  s.lambda = lambda;
  if (lambda == 1.0)
    return s;
  // tension_x increases with λx at fixed λy; the isotropic guess 1/sqrt(λ) is close.
  RootOptions o;
  o.initial_log_step = 1e-3;
  s.lambda_x = solve_increasing([&](double lx) { return law.tensions(lx, lambda)(0); },
                                1.0 / std::sqrt(lambda), "uniaxial arm: lateral stretch", o);
  s.force_per_width = law.tensions(s.lambda_x, lambda)(1) * s.lambda_x;
  return s;
}

double uniaxial_arm_energy(const MembraneLaw& law, double lambda) {
  // 5-point Gauss-Legendre on equal panels: N is smooth (the fibre switch at E = 0 is a C1 kink
  // of N' only), 64 panels give ~1e-12 relative on the laws used here.
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  const int n_panels = 64;
  const double h = (lambda - 1.0) / n_panels;
  double w = 0.0;
  for (int p = 0; p < n_panels; ++p) {
    const double mid = 1.0 + (p + 0.5) * h;
    for (int k = 0; k < 5; ++k)
      w += wg[k] * 0.5 * h * uniaxial_arm_state(law, mid + 0.5 * h * xg[k]).force_per_width;
  }
  return w;
}

PeelBalance t_peel_steady_state(const MembraneLaw& law, double G) {
  if (!(G > 0.0))
    throw std::invalid_argument("t_peel_steady_state: toughness G must be > 0");
  auto g = [&](double lambda) {
    return 2.0 * (lambda * uniaxial_arm_state(law, lambda).force_per_width -
                  uniaxial_arm_energy(law, lambda)) -
           G;
  };
  RootOptions o;
  o.initial_log_step = 1e-4;
  o.x_min = 0.5; // the walk starts at the stress-free λ = 1 and goes up (g(1) = −G < 0)
  o.x_tol_rel = 1e-13;
  PeelBalance b;
  b.toughness = G;
  b.lambda = solve_increasing(g, 1.0, "T-peel energy balance: arm stretch", o);
  b.force_per_width = uniaxial_arm_state(law, b.lambda).force_per_width;
  b.arm_energy = uniaxial_arm_energy(law, b.lambda);
  return b;
}

} // namespace mesowall::continuum
