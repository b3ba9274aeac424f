/// @file test_thick_wall_tube.cc
/// @brief ThickWallTube (conventions §4.2): quadrature, closed-form neo-Hooke limit, independent
/// integration in the current radius, the three tube modes, the hard k2 = 524.6 case.

#include "mesowall/continuum/thick_wall.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double R = 4.745, H = 0.43; // paper table 1

GohMaterial two_fibre(double alpha_deg) {
  return GohMaterial(GohParameters::two_fibre_tube(7.64, 996.6, 524.6, alpha_deg * pi / 180.0));
}

/// P and closed-vessel f by composite Simpson in the current radius r (conventions §4.2 as
/// written), with the kinematics coded again: ρ² = R_in² + λz (r² − r_in²).
void simpson_reference(const GohMaterial& m, double r_in, double lz, double& P, double& f) {
  const double Rin = R - 0.5 * H, Rout = R + 0.5 * H;
  const double r_out = std::sqrt(r_in * r_in + (Rout * Rout - Rin * Rin) / lz);
  const int n = 4000;
  const double dr = (r_out - r_in) / n;
  P = f = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = r_in + i * dr;
    const double rho = std::sqrt(Rin * Rin + lz * (r * r - r_in * r_in));
    const double lt = r / rho;
    const Eigen::Vector3d s = m.stress_hat(Eigen::Vector3d(1.0 / (lt * lz), lt, lz));
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    P += w * (s(1) - s(0)) / r;
    f += w * (2.0 * s(2) - s(1) - s(0)) * r;
  }
  P *= dr / 3.0;
  f *= pi * dr / 3.0;
}
} // namespace

TEST(ThickWallTube, GaussLegendreIsExactToDegree2nMinus1) {
  for (int n : {1, 2, 5, 12, 24}) {
    std::vector<double> x, w;
    gauss_legendre(n, x, w);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double q = 0.0;
      for (int i = 0; i < n; ++i)
        q += w[static_cast<std::size_t>(i)] * std::pow(x[static_cast<std::size_t>(i)], k);
      const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
      EXPECT_NEAR(q, exact, 1e-14) << "n " << n << " k " << k;
    }
  }
}

TEST(ThickWallTube, NeoHookePlaneStrainPressureMatchesClosedForm) {
  // k1 = 0, λz = 1: P = μ [ln(λ_in/λ_out) + 1/(2λ_out²) − 1/(2λ_in²)], λ = r/ρ.
  const double mu = 7.64;
  const ThickWallTube tw(GohMaterial(GohParameters::two_fibre_tube(mu, 0.0, 1.0, 0.5)), R, H);
  const double Rin = R - 0.5 * H, Rout = R + 0.5 * H;
  for (double r_in : {Rin * 1.05, Rin * 1.4, Rin * 2.0}) {
    const double r_out = std::sqrt(r_in * r_in + Rout * Rout - Rin * Rin);
    const double li = r_in / Rin, lo = r_out / Rout;
    const double P = mu * (std::log(li / lo) + 0.5 / (lo * lo) - 0.5 / (li * li));
    const TubeState s = tw.state(r_in, 1.0);
    EXPECT_NEAR(s.pressure, P, 1e-12 * P);
    EXPECT_NEAR(s.r_out, r_out, 1e-12);
    // And the inversion recovers r_in from P.
    const TubeState t = tw.solve_stretch(1.0, P);
    EXPECT_NEAR(t.r_in, r_in, 1e-11 * r_in);
  }
}

TEST(ThickWallTube, QuadratureMatchesIndependentSimpsonInCurrentRadius) {
  for (double alpha : {30.0, 40.0, 50.0}) {
    const GohMaterial m = two_fibre(alpha);
    const ThickWallTube tw(m, R, H, 24);
    const TubeState s = tw.solve_open(20.0);
    double P, f;
    simpson_reference(m, s.r_in, s.lambda_z, P, f);
    EXPECT_NEAR(P, 20.0, 1e-9 * 20.0) << alpha;
    EXPECT_NEAR(f, s.axial_force_closed, 1e-9 * std::abs(f)) << alpha;
    // Open ends: the wall resultant f + π r_in² P vanishes.
    EXPECT_NEAR(f + pi * s.r_in * s.r_in * P, 0.0, 1e-8 * std::abs(f)) << alpha;
  }
}

TEST(ThickWallTube, TwentyFourPointsAreConvergedTo1e10) {
  const GohMaterial m = two_fibre(30.0);
  const ThickWallTube fine(m, R, H, 200), used(m, R, H, 24), coarse(m, R, H, 4);
  const TubeState s = fine.solve_open(20.0);
  const TubeState t = used.state(s.r_in, s.lambda_z);
  EXPECT_NEAR(t.pressure, 20.0, 1e-10 * 20.0);
  EXPECT_NEAR(t.axial_force_wall, 0.0, 1e-10 * std::abs(s.axial_force_closed));
  // ... and the check can fail: 4 points are not.
  EXPECT_GT(std::abs(coarse.state(s.r_in, s.lambda_z).pressure - 20.0), 1e-7);
}

TEST(ThickWallTube, HardCaseAlpha30To20kPaSolvesWithMonotoneCurves) {
  std::vector<double> P;
  for (int i = 0; i <= 20; ++i)
    P.push_back(i);
  for (double alpha : {30.0, 40.0, 50.0}) {
    const ThickWallTube tw(two_fibre(alpha), R, H);
    const mesowall::Table t = tw.sweep_pressure(P);
    ASSERT_EQ(t.rows.size(), 21u);
    const auto lt = t.column("lambda_theta"), lz = t.column("lambda_z");
    const auto N = t.column("axial_force_wall_mN");
    EXPECT_DOUBLE_EQ(lt[0], 1.0);
    for (std::size_t i = 1; i < lt.size(); ++i) {
      EXPECT_GT(lt[i], lt[i - 1]);
      EXPECT_LT(lz[i], lz[i - 1]);
      EXPECT_NEAR(N[i], 0.0, 1e-9);
    }
    std::printf("thick wall alpha %2.0f: lambda_theta(20 kPa) = %.6f, lambda_z = %.6f\n", alpha,
                lt.back(), lz.back());
  }
  // The 30° tube inflates to λθ ≈ 1.9-2 before the fibres lock (paper fig. 3).
  const TubeState s = ThickWallTube(two_fibre(30.0), R, H).solve_open(20.0);
  EXPECT_GT(s.lambda_theta, 1.85);
  EXPECT_LT(s.lambda_theta, 2.05);
}

TEST(ThickWallTube, StretchForceAndOpenModesAreConsistent) {
  const ThickWallTube tw(GohMaterial(GohParameters::four_fibre_tube_table3()), 0.2235 - 0.0325,
                         0.065);
  const double P = 100.0 * 0.133322;
  const TubeState a = tw.solve_stretch(1.73, P);
  EXPECT_NEAR(a.pressure, P, 1e-10 * P);
  EXPECT_NEAR(a.axial_force_closed, a.axial_force_wall - pi * a.r_in * a.r_in * P, 1e-12);
  // Prescribing the closed-vessel force found at λz = 1.73 gives λz = 1.73 back.
  const TubeState b = tw.solve_force(a.axial_force_closed, P);
  EXPECT_NEAR(b.lambda_z, 1.73, 1e-10);
  EXPECT_NEAR(b.r_in, a.r_in, 1e-10 * a.r_in);
  const TubeState c = tw.solve_wall_force(a.axial_force_wall, P);
  EXPECT_NEAR(c.lambda_z, 1.73, 1e-10);
  // Open ends: a stretch that makes the wall resultant zero.
  const TubeState o = tw.solve_open(P);
  EXPECT_NEAR(o.axial_force_wall, 0.0, 1e-9);
  const TubeState o2 = tw.solve_stretch(o.lambda_z, P);
  EXPECT_NEAR(o2.axial_force_wall, 0.0, 1e-8);
  // A larger axial force needs a larger stretch.
  const TubeState d = tw.solve_force(a.axial_force_closed + 5.0, P);
  EXPECT_GT(d.lambda_z, 1.73);
  std::printf("four-fibre tube, 100 mmHg, lambda_z 1.73: OD %.6f mm, f_closed %.6f mN; open "
              "ends lambda_z %.6f\n",
              a.outer_diameter, a.axial_force_closed, o.lambda_z);
}

TEST(ThickWallTube, SweepTablesHaveTheSpecColumns) {
  const ThickWallTube tw(two_fibre(40.0), R, H);
  const mesowall::Table t = tw.sweep_pressure({0.0, 5.0, 10.0}, 0.0);
  for (const char* c : {"P_kPa", "lambda_theta", "lambda_z", "outer_diameter_mm", "axial_force_mN",
                        "r_in_mm", "thickness_mm", "r_out_mm"})
    EXPECT_GE(t.find(c), 0) << c;
  EXPECT_EQ(t.columns.front(), "P_kPa");
  const auto od = t.column("outer_diameter_mm"), ro = t.column("r_out_mm");
  for (std::size_t i = 0; i < od.size(); ++i)
    EXPECT_DOUBLE_EQ(od[i], 2.0 * ro[i]);
  const mesowall::Table f = tw.sweep_axial_force(10.0, {0.0, 50.0, 100.0}, true);
  EXPECT_EQ(f.columns.front(), "F_mN");
  const auto fc = f.column("axial_force_mN");
  EXPECT_NEAR(fc[1], 50.0, 1e-8);
  EXPECT_NEAR(fc[2], 100.0, 1e-8);
}

TEST(ThickWallTube, SweepTiming21Steps) {
  std::vector<double> P;
  for (int i = 0; i <= 20; ++i)
    P.push_back(i);
  const ThickWallTube tw(two_fibre(30.0), R, H);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const mesowall::Table t = tw.sweep_pressure(P);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
    ASSERT_EQ(t.rows.size(), 21u);
  }
  std::printf("thick-wall 21-step open-end sweep (alpha 30, 24 points): %.3f ms (best of 5)\n",
              best);
}

TEST(ThickWallTube, NeoHookeOpenEndsSolveBeyondTheFixedStretchPressureBound) {
  // Plane strain (λz = 1) neo-Hooke: P(r_in) increases towards μ ln(R_out/R_in) (= 0.69 kPa
  // here) as r_in → ∞, so 1 kPa has no equilibrium at λz = 1, while the open tube (free λz)
  // has one.
  const double mu = 7.64;
  const GohMaterial m(GohParameters::two_fibre_tube(mu, 0.0, 524.6, 0.5));
  const ThickWallTube tw(m, R, H);
  const double bound = mu * std::log((R + 0.5 * H) / (R - 0.5 * H));
  EXPECT_LT(bound, 1.0);
  EXPECT_THROW(tw.solve_stretch(1.0, 1.0), std::runtime_error);
  EXPECT_NO_THROW(tw.solve_stretch(1.0, 0.9 * bound));
  const TubeState s = tw.solve_open(1.0);
  double P, f;
  simpson_reference(m, s.r_in, s.lambda_z, P, f);
  EXPECT_NEAR(P, 1.0, 1e-9);
  EXPECT_NEAR(f + pi * s.r_in * s.r_in * P, 0.0, 1e-8 * std::abs(f));
  EXPECT_LT(s.lambda_z, 1.0); // an inflated open neo-Hooke tube shortens
}
