// The arm_stretch observable of the peel run against a closed form: a peeled matrix-only arm
// (neo-Hookean network, no fibres) hangs in uniaxial tension along its reference length, so its
// stretch lambda at the peel force per reference width F satisfies the incompressible
// neo-Hookean membrane's uniaxial law F = mu0 h (lambda - lambda^-2).
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::dpd;

namespace {
/// lambda with mu0 h (lambda - lambda^-2) = F (monotonic for lambda > 0: bisection).
double neo_hookean_uniaxial_stretch(double force_per_width, double mu0h) {
  double lo = 1.0, hi = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mu0h * (mid - 1.0 / (mid * mid)) < force_per_width ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
} // namespace

TEST(PeelArmStretch, MatrixOnlyArmStretchIsTheNeoHookeanUniaxialStretchAtThePeelForce) {
  auto c = peel_test::small_matrix_strip();
  c.width = 0.6;
  c.length = 2.4;
  c.k_mm_mean = 0.1; // a tough, compliant interface: G/2 ~ 0.9 mN/mm, arm strain ~ 20 %
  c.k_mm_sd = 0.01;
  c.l_crit_mean = 0.85;
  c.l_crit_sd = 0.2125;
  c.quasi_static_ratio = 0.01; // the grip force is the arm tension
  c.drag_factor = 0.5;
  c.grip_drag_factor = 0.5;
  c.end_displacement = 1.8;
  const PeelRun r = run_peel_seed(c, 3);
  const auto a = r.table.column("delamination_length_mm");
  const auto f = r.table.column("peel_force_per_width_mN_per_mm");
  const auto l = r.table.column("arm_stretch");
  const double mu0h = c.matrix.mu0 * 0.5 * c.thickness; // each layer is H/2 thick
  double fm = 0.0, lm = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (l[i] > 0.0 && i > a.size() / 3) {
      fm += f[i];
      lm += l[i];
      ++n;
    }
  ASSERT_GT(n, 10);
  fm /= n;
  lm /= n;
  const double expected = neo_hookean_uniaxial_stretch(fm, mu0h);
  std::printf("matrix-only arm: F %.4f mN/mm, arm stretch %.4f, neo-Hookean uniaxial %.4f "
              "(%d rows, %ld steps, %.2f s CPU)\n",
              fm, lm, expected, n, r.n_steps, r.cpu_seconds);
  ASSERT_GT(expected - 1.0, 0.05); // the arm is really stretched
  EXPECT_NEAR(lm - 1.0, expected - 1.0, 0.05 * (expected - 1.0));
}
