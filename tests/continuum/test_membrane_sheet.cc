/// @file test_membrane_sheet.cc
/// @brief Membrane sheet with equal edge forces (conventions §4.1): equi-biaxial neo-Hooke closed
/// form, symmetry at α = 45°, balance residuals, the figure-4 sheets.

#include "mesowall/continuum/membrane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double L = 10.0, H = 0.5, mu = 7.64;

GohMembraneLaw sheet(double alpha_deg, double k1 = 996.6, double k2 = 524.6) {
  return GohMembraneLaw(
      GohMaterial(GohParameters::two_fibre_sheet(mu, k1, k2, alpha_deg * pi / 180.0)), H,
      GohMembraneLaw::Frame::sheet);
}
} // namespace

TEST(MembraneSheet, NeoHookeEquibiaxialMatchesClosedForm) {
  // λx = λy = λ: σ = μ(λ² − λ^{-4}), h = H/λ², F = σ h L λ = μ(λ² − λ^{-4}) H L / λ.
  const GohMembraneLaw law = sheet(30.0, 0.0);
  for (double l : {1.02, 1.3, 2.0}) {
    const double F = mu * (l * l - std::pow(l, -4)) * H * L / l;
    const SheetState s = solve_sheet(law, L, L, H, F);
    EXPECT_NEAR(s.lambda_x, l, 1e-11);
    EXPECT_NEAR(s.lambda_y, l, 1e-11);
    EXPECT_NEAR(s.thickness, H / (l * l), 1e-12);
  }
}

TEST(MembraneSheet, FibresAt45DegreesGiveEqualStretches) {
  const GohMembraneLaw law = sheet(45.0);
  for (double F : {10.0, 50.0, 100.0}) {
    const SheetState s = solve_sheet(law, L, L, H, F);
    EXPECT_NEAR(s.lambda_x, s.lambda_y, 1e-11) << F;
    EXPECT_GT(s.lambda_x, 1.0);
  }
}

TEST(MembraneSheet, EdgeBalancesHoldForTheFigure4Sheets) {
  for (double alpha : {30.0, 40.0}) {
    const GohMembraneLaw law = sheet(alpha);
    std::vector<double> F;
    for (int i = 0; i <= 10; ++i)
      F.push_back(10.0 * i);
    const mesowall::Table t = sweep_sheet(law, L, L, H, F);
    EXPECT_EQ(t.columns,
              (std::vector<std::string>{"F_mN", "lambda_x", "lambda_y", "thickness_mm"}));
    for (const auto& row : t.rows) {
      const Eigen::Vector2d T = law.tensions(row[1], row[2]);
      EXPECT_NEAR(T(0) * L * row[2], row[0], 1e-10 * (1.0 + row[0]));
      EXPECT_NEAR(T(1) * L * row[1], row[0], 1e-10 * (1.0 + row[0]));
    }
    // α from the y axis: 30° fibres lie closer to y, so the sheet widens more along x.
    std::printf("sheet alpha %2.0f: F = 100 mN: lambda_x %.6f, lambda_y %.6f\n", alpha,
                t.rows.back()[1], t.rows.back()[2]);
  }
  const SheetState a30 = solve_sheet(sheet(30.0), L, L, H, 100.0);
  const SheetState a40 = solve_sheet(sheet(40.0), L, L, H, 100.0);
  EXPECT_GT(a30.lambda_x, a40.lambda_x);
  EXPECT_GT(a30.lambda_x, a30.lambda_y);
}

// Unequal edge forces (the planar biaxial protocols 1:0.5 and 0.5:1, and uniaxial 1:0): both
// balances hold with each edge pair's own force, and the neo-Hookean uniaxial closed form
// (F = mu H L (lambda - lambda^-2), lambda_y = lambda^-1/2) is met.
TEST(MembraneSheet, UnequalEdgeForceSharesBalanceEachEdgePair) {
  const GohMembraneLaw law = sheet(40.0);
  for (const auto& [sx, sy] : {std::pair{1.0, 0.5}, std::pair{0.5, 1.0}, std::pair{1.0, 0.0}}) {
    const mesowall::Table t = sweep_sheet(law, L, L, H, {0.0, 20.0, 50.0, 100.0}, sx, sy);
    for (const auto& row : t.rows) {
      const Eigen::Vector2d T = law.tensions(row[1], row[2]);
      EXPECT_NEAR(T(0) * L * row[2], sx * row[0], 1e-10 * (1.0 + row[0])) << sx << ":" << sy;
      EXPECT_NEAR(T(1) * L * row[1], sy * row[0], 1e-10 * (1.0 + row[0])) << sx << ":" << sy;
    }
  }
  const GohMembraneLaw nh = sheet(30.0, 0.0);
  for (double l : {1.1, 1.5}) {
    const double F = mu * H * L * (l - 1.0 / (l * l));
    const SheetState s = solve_sheet(nh, L, L, H, F, nullptr, 1.0, 0.0);
    EXPECT_NEAR(s.lambda_x, l, 1e-10);
    EXPECT_NEAR(s.lambda_y, 1.0 / std::sqrt(l), 1e-10);
  }
}

TEST(MembraneSheet, RectangularSheetScalesWithEdgeLengths) {
  // A 10 × 20 sheet with forces (F per edge) is the same state as a 10 × 10 sheet only if the
  // tensions match: σxx h = F/(Ly λy), σyy h = F/(Lx λx). Check against the law directly.
  const GohMembraneLaw law = sheet(45.0);
  const SheetState s = solve_sheet(law, 10.0, 20.0, H, 40.0);
  const Eigen::Vector2d T = law.tensions(s.lambda_x, s.lambda_y);
  EXPECT_NEAR(T(0) * 20.0 * s.lambda_y, 40.0, 1e-10 * 40.0);
  EXPECT_NEAR(T(1) * 10.0 * s.lambda_x, 40.0, 1e-10 * 40.0);
  EXPECT_GT(s.lambda_y, s.lambda_x); // the shorter y edges carry the same force: larger stress
}
