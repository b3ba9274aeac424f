/// @file test_membrane_tube.cc
/// @brief Membrane tube (conventions §4.1): neo-Hooke closed forms, equilibrium residuals, the
/// three modes, a user-defined MembraneLaw, the hard k2 = 524.6 case and the 21-step sweep time.

#include "mesowall/continuum/membrane.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double R = 4.745, H = 0.43, mu = 7.64;

GohMembraneLaw two_fibre(double alpha_deg, double k1 = 996.6, double k2 = 524.6) {
  return GohMembraneLaw(
      GohMaterial(GohParameters::two_fibre_tube(mu, k1, k2, alpha_deg * pi / 180.0)), H,
      GohMembraneLaw::Frame::tube);
}

/// Independently coded incompressible neo-Hooke membrane: σ11 = μ(l1² − λ3²), h = H λ3.
class NeoHookeLaw : public MembraneLaw {
 public:
  Eigen::Vector2d tensions(double l1, double l2) const override {
    const double l3 = 1.0 / (l1 * l2);
    return Eigen::Vector2d(mu * (l1 * l1 - l3 * l3), mu * (l2 * l2 - l3 * l3)) * H * l3;
  }
  double thickness(double l1, double l2) const override { return H / (l1 * l2); }
};
/// Neo-Hooke with a finite range (like a WLC network near l_max): beyond l1 = 1.35 it throws
/// std::overflow_error or returns +inf tensions.
class LimitedLaw : public NeoHookeLaw {
 public:
  explicit LimitedLaw(bool throws)
      : throws_(throws) {}
  Eigen::Vector2d tensions(double l1, double l2) const override {
    if (l1 > 1.35) {
      if (throws_)
        throw std::overflow_error("LimitedLaw: l1 beyond 1.35");
      return Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    }
    return NeoHookeLaw::tensions(l1, l2);
  }

 private:
  bool throws_;
};
} // namespace

TEST(MembraneTube, LawsThatThrowOrDivergeBeyondTheirRangeStillSolve) {
  const double lt = 1.3, h = H / std::sqrt(lt);
  const double P = mu * (lt * lt - 1.0 / lt) * h / (R * lt - 0.5 * h);
  for (bool throws : {true, false}) {
    const LimitedLaw law(throws);
    const TubeState s = solve_tube_open(law, R, H, P);
    EXPECT_NEAR(s.lambda_theta, lt, 1e-11) << throws;
    EXPECT_NEAR(s.lambda_z, 1.0 / std::sqrt(lt), 1e-11) << throws;
  }
  // A pressure whose equilibrium lies beyond the range is an error, not a wrong answer.
  EXPECT_THROW(solve_tube_open(LimitedLaw(true), R, H, 0.75), std::runtime_error);
}

TEST(MembraneTube, NeoHookeOpenEndsMatchesClosedForm) {
  // σzz = 0 ⇒ λz = λθ^{-1/2}; σθθ h = μ(λθ² − 1/λθ) H λθ^{-1/2} = P (R λθ − h/2).
  const GohMembraneLaw law = two_fibre(30.0, 0.0);
  for (double lt : {1.05, 1.3, 1.8}) {
    const double lz = 1.0 / std::sqrt(lt), h = H / std::sqrt(lt);
    const double P = mu * (lt * lt - 1.0 / lt) * h / (R * lt - 0.5 * h);
    const TubeState s = solve_tube_open(law, R, H, P);
    EXPECT_NEAR(s.lambda_theta, lt, 1e-11);
    EXPECT_NEAR(s.lambda_z, lz, 1e-11);
    EXPECT_NEAR(s.thickness, h, 1e-12);
    EXPECT_NEAR(s.outer_diameter, 2.0 * (R * lt + 0.5 * h), 1e-10);
  }
}

TEST(MembraneTube, NeoHookePrescribedStretchMatchesClosedForm) {
  // At λz = 1.2: P = μ(λθ² − λr²) h / (R λθ − h/2), N = 2π R λθ h μ(λz² − λr²).
  const GohMembraneLaw law = two_fibre(30.0, 0.0);
  const double lz = 1.2, lt = 1.4, lr = 1.0 / (lt * lz), h = H * lr;
  const double P = mu * (lt * lt - lr * lr) * h / (R * lt - 0.5 * h);
  const TubeState s = solve_tube_stretch(law, R, H, lz, P);
  EXPECT_NEAR(s.lambda_theta, lt, 1e-11);
  const double N = 2.0 * pi * R * lt * h * mu * (lz * lz - lr * lr);
  EXPECT_NEAR(s.axial_force_wall, N, 1e-9 * N);
  const double r_in = R * lt - 0.5 * h;
  EXPECT_NEAR(s.axial_force_closed, N - pi * r_in * r_in * P, 1e-9 * N);
}

TEST(MembraneTube, UserLawGivesTheSameAnswerAsTheGohLawWithK1Zero) {
  const NeoHookeLaw nh;
  const GohMembraneLaw goh = two_fibre(40.0, 0.0);
  for (double P : {0.3, 1.0, 2.0}) {
    const TubeState a = solve_tube_open(nh, R, H, P), b = solve_tube_open(goh, R, H, P);
    EXPECT_NEAR(a.lambda_theta, b.lambda_theta, 1e-11);
    EXPECT_NEAR(a.lambda_z, b.lambda_z, 1e-11);
  }
  // Closed vessel below its inflation limit point (a closed neo-Hookean tube has one).
  const TubeState c = solve_tube_force(nh, R, H, 30.0, 0.3),
                  d = solve_tube_force(goh, R, H, 30.0, 0.3);
  EXPECT_NEAR(c.lambda_z, d.lambda_z, 1e-11);
  EXPECT_NEAR(c.lambda_theta, d.lambda_theta, 1e-11);
  EXPECT_NEAR(c.axial_force_closed, 30.0, 1e-9);
  // Beyond the limit point there is no equilibrium: a clear error, not a wrong answer.
  EXPECT_THROW(solve_tube_stretch(nh, R, H, 1.0, 2.0), std::runtime_error);
}

TEST(MembraneTube, OpenEndResidualsVanishOnTheHardCase) {
  for (double alpha : {30.0, 40.0, 50.0}) {
    const GohMembraneLaw law = two_fibre(alpha);
    for (double P : {1.0, 5.0, 20.0}) {
      const TubeState s = solve_tube_open(law, R, H, P);
      const Eigen::Vector2d T = law.tensions(s.lambda_theta, s.lambda_z);
      const double r_in = R * s.lambda_theta - 0.5 * law.thickness(s.lambda_theta, s.lambda_z);
      EXPECT_NEAR(T(0), P * r_in, 1e-10 * P * r_in) << alpha << " " << P;
      EXPECT_NEAR(T(1), 0.0, 1e-10 * T(0)) << alpha << " " << P;
      EXPECT_NEAR(s.axial_force_wall, 0.0, 1e-8);
    }
  }
}

TEST(MembraneTube, HardCaseAlpha30To20kPaFigure3Curves) {
  std::vector<double> P;
  for (int i = 0; i <= 20; ++i)
    P.push_back(i);
  for (double alpha : {30.0, 40.0, 50.0}) {
    const mesowall::Table t = sweep_tube_pressure(two_fibre(alpha), R, H, P);
    const auto lt = t.column("lambda_theta"), lz = t.column("lambda_z");
    for (std::size_t i = 1; i < lt.size(); ++i) {
      EXPECT_GT(lt[i], lt[i - 1]);
      EXPECT_LT(lz[i], lz[i - 1]);
    }
    std::printf("membrane alpha %2.0f:", alpha);
    for (std::size_t i = 0; i < lt.size(); i += 4)
      std::printf(" P=%2.0f (%.4f, %.4f)", P[i], lt[i], lz[i]);
    std::printf("\n");
  }
  // Fibre-locked inflation: at 20 kPa the 30° fibres are nearly inextensible,
  // sin²α λθ² + cos²α λz² ≈ 1 (within the small fibre strain E).
  const TubeState s = solve_tube_open(two_fibre(30.0), R, H, 20.0);
  const double I4 = 0.25 * s.lambda_theta * s.lambda_theta + 0.75 * s.lambda_z * s.lambda_z;
  EXPECT_GT(I4 - 1.0, 0.0);
  EXPECT_LT(I4 - 1.0, 0.1);
  EXPECT_GT(s.lambda_theta, 1.85);
  EXPECT_LT(s.lambda_theta, 2.05);
}

TEST(MembraneTube, ForceAndStretchModesRoundTrip) {
  const GohMembraneLaw law(GohMaterial(GohParameters::four_fibre_tube_table3()), 0.065,
                           GohMembraneLaw::Frame::tube);
  const double Rm = 0.191, P = 100.0 * 0.133322;
  const TubeState a = solve_tube_stretch(law, Rm, 0.065, 1.73, P);
  const TubeState b = solve_tube_force(law, Rm, 0.065, a.axial_force_closed, P);
  EXPECT_NEAR(b.lambda_z, 1.73, 1e-10);
  EXPECT_NEAR(b.lambda_theta, a.lambda_theta, 1e-10);
  const TubeState c = solve_tube_wall_force(law, Rm, 0.065, a.axial_force_wall, P);
  EXPECT_NEAR(c.lambda_z, 1.73, 1e-10);
  // Closed vessel: 2π r_mid h σzz = f + π r_in² P.
  const Eigen::Vector2d T = law.tensions(b.lambda_theta, b.lambda_z);
  EXPECT_NEAR(2.0 * pi * b.r_mid * T(1), a.axial_force_closed + pi * b.r_in * b.r_in * P, 1e-9);
  // f-l sweep at 100 mmHg: monotone in the force.
  const mesowall::Table t = sweep_tube_axial_force(law, Rm, 0.065, P, {0, 3, 6, 9, 12, 15, 18});
  const auto lz = t.column("lambda_z"), f = t.column("axial_force_mN");
  for (std::size_t i = 1; i < lz.size(); ++i) {
    EXPECT_GT(lz[i], lz[i - 1]);
    EXPECT_NEAR(f[i], t.rows[i][0], 1e-9);
  }
}

TEST(MembraneTube, SweepTiming21Steps) {
  std::vector<double> P;
  for (int i = 0; i <= 20; ++i)
    P.push_back(i);
  const GohMembraneLaw law = two_fibre(30.0);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const mesowall::Table t = sweep_tube_pressure(law, R, H, P);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
    ASSERT_EQ(t.rows.size(), 21u);
    EXPECT_EQ(t.columns.front(), "P_kPa");
  }
  std::printf("membrane 21-step open-end sweep (alpha 30): %.3f ms (best of 5)\n", best);
}
