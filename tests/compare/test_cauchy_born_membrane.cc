/// @file test_cauchy_born_membrane.cc
/// @brief The Cauchy-Born membrane of the DPD lattice (conventions §4.3): for the neo_hookean
/// matrix it is the GOH membrane (κ = 0) to rounding, its window makes it independent of the patch
/// size, the lattice is stress-free, and wlc_pow has the small-strain moduli of conventions §3.

#include "mesowall/compare/cauchy_born.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

using namespace mesowall;
using namespace mesowall::compare;

namespace {

Case tube_case(double alpha_deg, dpd::MatrixConfig::Model model) {
  Case c;
  c.name = "cb_test_tube";
  c.geometry.kind = dpd::GeometryConfig::Kind::tube;
  c.geometry.radius = 4.745;
  c.geometry.thickness = 0.43;
  c.fibres.alpha_deg = alpha_deg;
  c.matrix.model = model;
  c.geometry.l0 = 1.485;
  c.fibres.l0 = alpha_deg == 40.0 ? 1.440 : 1.485;
  return c;
}

Case sheet_case(double alpha_deg, dpd::MatrixConfig::Model model) {
  Case c = tube_case(alpha_deg, model);
  c.name = "cb_test_sheet";
  c.geometry.kind = dpd::GeometryConfig::Kind::sheet;
  c.geometry.thickness = 0.5;
  c.geometry.l0 = 0.206;
  c.fibres.l0 = alpha_deg == 40.0 ? 0.204 : 0.206;
  return c;
}

double rel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

const std::vector<std::pair<double, double>> stretches{
    {1.0, 1.0},  {1.05, 1.0}, {1.0, 1.05}, {1.3, 0.9},  {0.9, 1.3},  {1.2, 1.2},
    {1.6, 0.85}, {0.8, 0.8},  {1.1, 1.25}, {1.45, 1.1}, {0.95, 1.02}};

/// Expects the membrane tensions of a and b to agree within 1e-6 (relative) at every stretch of
/// `stretches` but F = I; `what` names the case in a failure message.
template <class A, class B>
void expect_same_tensions(const A& a, const B& b, const std::string& what) {
  for (auto [l1, l2] : stretches) {
    if (l1 == 1.0 && l2 == 1.0)
      continue;
    EXPECT_LT(rel(a.tensions(l1, l2), b.tensions(l1, l2)), 1e-6)
        << what << ", l = (" << l1 << ", " << l2 << ")";
  }
}

} // namespace

TEST(CauchyBornMembrane, NeoHookeanLatticeIsTheGohMembraneOnTubes) {
  for (double alpha : {30.0, 40.0, 50.0}) {
    const Case c = tube_case(alpha, dpd::MatrixConfig::Model::neo_hookean);
    const CauchyBornMembrane cb(c);
    const auto goh = goh_membrane_law(c);
    int compared = 0;
    for (auto [l1, l2] : stretches) {
      const Eigen::Vector2d a = cb.tensions(l1, l2), b = goh.tensions(l1, l2);
      if (l1 == 1.0 && l2 == 1.0) {
        EXPECT_LT(a.norm(), 1e-9) << "stress-free reference, alpha " << alpha;
        continue;
      }
      // The DPD fibre springs cap the exponent k2 (λ² − 1)² at 300 (overflow guard of
      // dpd/terms/fibre_springs, forces < 1e135 mN); beyond it the lattice is deliberately not
      // the GOH law. The diagonal fibres at ±α from the axis (l2): λ² = l1² sin²α + l2² cos²α.
      const double sa = std::sin(alpha * M_PI / 180.0), ca = std::cos(alpha * M_PI / 180.0);
      const double e = l1 * l1 * sa * sa + l2 * l2 * ca * ca - 1.0;
      if (c.fibres.diagonal.k2 * e * e > 300.0) {
        EXPECT_TRUE(std::isfinite(a.norm())) << "alpha " << alpha;
        continue;
      }
      ++compared;
      EXPECT_LT(rel(a, b), 1e-6) << "alpha " << alpha << " l = (" << l1 << ", " << l2 << "): CB "
                                 << a.transpose() << " GOH " << b.transpose();
      EXPECT_NEAR(cb.thickness(l1, l2), goh.thickness(l1, l2), 1e-12);
    }
    EXPECT_GE(compared, 8) << "alpha " << alpha;
  }
}

TEST(CauchyBornMembrane, NeoHookeanLatticeIsTheGohMembraneOnSheets) {
  for (double alpha : {30.0, 40.0}) {
    const Case c = sheet_case(alpha, dpd::MatrixConfig::Model::neo_hookean);
    const CauchyBornMembrane cb(c);
    const auto goh = goh_membrane_law(c);
    expect_same_tensions(cb, goh, "alpha " + std::to_string(alpha));
  }
}

TEST(CauchyBornMembrane, FourFibreNeoHookeanLatticeIsTheGohMembrane) {
  Case c = tube_case(30.0, dpd::MatrixConfig::Model::neo_hookean);
  c.geometry.radius = 0.191;
  c.geometry.thickness = 0.065;
  c.fibres.layout = dpd::FibreConfig::Layout::four_fibre;
  c.matrix.mu0 = 21.22;
  c.fibres.diagonal = {0.04, 1.16};
  c.fibres.circumferential = {7.025, 0.09};
  c.fibres.axial = {9.25, 0.07};
  c.geometry.l0 = 0.04277;
  c.fibres.l0 = 0.04311;
  const CauchyBornMembrane cb(c);
  const auto goh = goh_membrane_law(c);
  expect_same_tensions(cb, goh, "four-fibre neo_hookean");
  // The paper's four-fibre matrix (table 3: wlc_pow, k_a = 0, l_max/l0 = 2) on the same lattice:
  // independent of the patch size, stress-free at F = I.
  Case w = c;
  w.matrix.model = dpd::MatrixConfig::Model::wlc_pow;
  w.matrix.k_a = 0.0;
  w.matrix.l_max_ratio = 2.0;
  CauchyBornOptions small, big;
  small.window_periods = 1;
  big.window_periods = 5;
  const CauchyBornMembrane a(w, small), b(w, big);
  EXPECT_GT(b.n_particles(), 2 * a.n_particles());
  EXPECT_LT(a.tensions(1.0, 1.0).norm(), 1e-9);
  expect_same_tensions(a, b, "four-fibre wlc_pow");
}

TEST(CauchyBornMembrane, IndependentOfPatchSize) {
  for (auto model : {dpd::MatrixConfig::Model::neo_hookean, dpd::MatrixConfig::Model::wlc_pow})
    for (double alpha : {30.0, 40.0, 50.0}) {
      const Case c = tube_case(alpha, model);
      CauchyBornOptions small, big;
      small.window_periods = 1;
      big.window_periods = 6;
      const CauchyBornMembrane a(c, small), b(c, big);
      EXPECT_GT(b.n_particles(), 2 * a.n_particles());
      expect_same_tensions(a, b, "alpha " + std::to_string(alpha));
    }
}

TEST(CauchyBornMembrane, WlcPowSmallStrainModuli) {
  // conventions §3: small-strain shear modulus mu0 h0, area modulus (2 mu0 + k_a) h0. Matrix only.
  Case c = sheet_case(30.0, dpd::MatrixConfig::Model::wlc_pow);
  c.fibres.layout = dpd::FibreConfig::Layout::none;
  for (double k_a : {0.0, 7.64, 30.0}) {
    c.matrix.k_a = k_a;
    const CauchyBornMembrane cb(c);
    const double e = 1e-5, mu = c.matrix.mu0, h = c.geometry.thickness;
    // Pure shear (1+e, 1/(1+e)): N1 - N2 = 2 (2 mu h) e to first order... tension difference
    // = 4 mu h e (Cauchy, small strain).
    const Eigen::Vector2d s = cb.tensions(1.0 + e, 1.0 / (1.0 + e));
    EXPECT_NEAR((s[0] - s[1]) / (4.0 * e), mu * h, 0.02 * mu * h) << "k_a " << k_a;
    // Equibiaxial (1+e, 1+e): mean tension = K_area * 2e with K_area = (2 mu + k_a) h... the 2D
    // bulk modulus of the area-change: N = K (dA/A) = K 2e.
    const Eigen::Vector2d b = cb.tensions(1.0 + e, 1.0 + e);
    EXPECT_NEAR(0.5 * (b[0] + b[1]) / (2.0 * e), (2.0 * mu + k_a) * h, 0.02 * (2 * mu + k_a) * h)
        << "k_a " << k_a;
  }
}

TEST(CauchyBornMembrane, ReportsEvaluationCost) {
  const Case c = tube_case(40.0, dpd::MatrixConfig::Model::wlc_pow);
  const CauchyBornMembrane cb(c);
  const int n = 200;
  const auto t0 = std::chrono::steady_clock::now();
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += cb.tensions(1.0 + 0.001 * i, 1.0 - 0.0005 * i)[0];
  const double us =
      1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  std::cout << "[cauchy_born] patch " << cb.n_particles() << " particles, window "
            << cb.window_area() << " mm^2, " << us << " us per tensions() call\n";
  EXPECT_TRUE(std::isfinite(sum));
}
