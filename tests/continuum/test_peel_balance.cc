/// @file test_peel_balance.cc
/// @brief Steady T-peel energy balance with extensible arms: the neo-Hookean arm against the
/// closed-form cubic, the inextensible limit F = G/2 and its first-order correction, and the GOH
/// arm's stored energy against the strain energy at the uniaxial state.

#include "mesowall/continuum/peel_balance.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double h = 0.25; // one layer of the peel strip, mm

GohMembraneLaw arm(double mu, double alpha_deg, double k1, double k2) {
  return GohMembraneLaw(
      GohMaterial(GohParameters::two_fibre_sheet(mu, k1, k2, alpha_deg * pi / 180.0)), h,
      GohMembraneLaw::Frame::sheet);
}

/// Largest real root of λ³ + p λ + q = 0 (Cardano, or the trigonometric form for three roots).
double largest_cubic_root(double p, double q) {
  const double d = q * q / 4.0 + p * p * p / 27.0;
  if (d >= 0.0)
    return std::cbrt(-q / 2.0 + std::sqrt(d)) + std::cbrt(-q / 2.0 - std::sqrt(d));
  const double r = 2.0 * std::sqrt(-p / 3.0);
  return r * std::cos(std::acos(3.0 * q / (p * r)) / 3.0);
}
} // namespace

TEST(PeelBalance, NeoHookeanArmMatchesTheClosedFormCubic) {
  // N = μh(λ − λ⁻²), w = μh(λ²/2 + 1/λ − 3/2): 2(λN − w) = G gives
  // λ³ + (3 − G/(μh)) λ − 4 = 0.
  const double mu = 7.64;
  const GohMembraneLaw law = arm(mu, 30.0, 0.0, 1.0);
  for (double G : {0.5, 5.0, 51.0}) {
    const double l = largest_cubic_root(3.0 - G / (mu * h), -4.0);
    const PeelBalance b = t_peel_steady_state(law, G);
    EXPECT_NEAR(b.lambda, l, 1e-9 * l) << "G " << G;
    EXPECT_NEAR(b.force_per_width, mu * h * (l - 1.0 / (l * l)), 1e-9 * b.force_per_width);
    EXPECT_NEAR(b.arm_energy, mu * h * (l * l / 2.0 + 1.0 / l - 1.5), 1e-9 * b.force_per_width);
  }
}

TEST(PeelBalance, InextensibleLimitIsHalfTheToughnessWithTheFirstOrderCorrection) {
  // A stiff arm: F = G/(2(1 + ε/2)) + O(ε²) with ε = F/(3μh) (small-strain Young's modulus 3μ).
  const double G = 2.0;
  for (double mu : {1e3, 1e4, 1e5}) {
    const PeelBalance b = t_peel_steady_state(arm(mu, 30.0, 0.0, 1.0), G);
    const double eps = (G / 2.0) / (3.0 * mu * h);
    EXPECT_NEAR(b.force_per_width, G / 2.0, 0.6 * eps * G / 2.0) << "mu " << mu;
    EXPECT_NEAR(b.force_per_width, G / (2.0 * (1.0 + eps / 2.0)), 3.0 * eps * eps * G / 2.0)
        << "mu " << mu;
    EXPECT_NEAR(b.lambda - 1.0, eps, 3.0 * eps * eps);
  }
}

TEST(PeelBalance, GohArmEnergyIsTheStrainEnergyOfTheUniaxialState) {
  // w(λ) = h W(λx, λ, 1/(λx λ)): the quadrature of N against the material's own energy; and the
  // balance 2(λN − w) = G at the solved stretch. Table-4 fibres at 30 and 60 deg from the arm.
  for (double alpha : {30.0, 60.0}) {
    const GohMembraneLaw law = arm(7.64, alpha, 996.6, 524.6);
    for (double G : {5.0, 51.0, 76.0}) {
      const PeelBalance b = t_peel_steady_state(law, G);
      const ArmState s = uniaxial_arm_state(law, b.lambda);
      EXPECT_NEAR(std::abs(law.tensions(s.lambda_x, b.lambda)(0)), 0.0, 1e-9 * b.force_per_width);
      const double W = law.material().energy_principal(
          Eigen::Vector3d(s.lambda_x, b.lambda, 1.0 / (s.lambda_x * b.lambda)));
      EXPECT_NEAR(b.arm_energy, h * W, 1e-7 * b.arm_energy + 1e-12) << alpha << " " << G;
      EXPECT_NEAR(2.0 * (b.lambda * b.force_per_width - b.arm_energy), G, 1e-8 * G);
      EXPECT_GT(b.force_per_width, G / (2.0 * b.lambda)); // w > 0 raises F above G/(2λ)
      EXPECT_LT(b.force_per_width, G / 2.0);              // ... but never up to G/2
    }
  }
}
