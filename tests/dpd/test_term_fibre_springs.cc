/// Tests of FibreSprings: eq. 2.11 under uniaxial stretch (written independently here), tension
/// only, exponent guard (no inf/NaN at stretch 1.5 with k2 = 524.6), k2 = 0 limit, FD checks.
#include "term_test_support.h"

#include <mesowall/dpd/terms/fibre_springs.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

namespace {
/// Two particles on the x axis at distance l0, one bond with d_f0 and h0.
WallMesh single_bond(double l0, double d_f0, double h0) {
  WallMesh m;
  m.X0.setZero(3, 2);
  m.X0(0, 1) = l0;
  m.kind.assign(2, ParticleKind::fibre);
  m.layer.assign(2, 0);
  m.h0 = Eigen::VectorXd::Constant(2, h0);
  m.triangle_h0.resize(0);
  FibreFamily f;
  f.name = "diagonal_plus";
  f.bonds = {{0, 1}};
  f.d_f0 = {d_f0};
  m.topology.fibre_families.push_back(f);
  return m;
}

/// Eq. 2.11 with eq. A9: F = 2 k1 (d_f h) (l/l0)^2 (l^2/l0^2 - 1) exp(k2 (l^2/l0^2 - 1)^2),
/// d_f h = l0 d_f0 h0 / l.
double eq_2_11(double k1, double k2, double l0, double d_f0, double h0, double l) {
  const double dfh = l0 * d_f0 * h0 / l;
  const double r = l * l / (l0 * l0);
  return 2.0 * k1 * dfh * r * (r - 1.0) * std::exp(k2 * (r - 1.0) * (r - 1.0));
}
} // namespace

TEST(TermFibreSprings, SingleBondUniaxialStretchReproducesEq211) {
  const double l0 = 1.484, d_f0 = 1.484 * std::sin(M_PI / 3), h0 = 0.43;
  const double k1 = 996.6, k2 = 524.6;
  WallMesh m = single_bond(l0, d_f0, h0);
  FibreSprings term(m, {FibreLaw{k1, k2}});
  for (double lam : {1.0001, 1.01, 1.05, 1.1, 1.2, 1.3}) {
    Positions x = m.X0;
    x(0, 1) = lam * l0;
    const Positions f = forces(term, x);
    const double ref = eq_2_11(k1, k2, l0, d_f0, h0, lam * l0);
    // particle 1 is pulled back towards particle 0 with magnitude F_f
    EXPECT_NEAR(-f(0, 1), ref, 1e-10 * ref) << "stretch " << lam;
    EXPECT_NEAR(f(0, 0), ref, 1e-10 * ref);
    EXPECT_EQ(f(1, 1), 0.0);
    EXPECT_NEAR(term.tension(x, 0), ref, 1e-10 * ref);
    // energy V0 k1/(2 k2) (exp(k2 E^2) - 1)
    const double e = lam * lam - 1.0;
    const double u = d_f0 * l0 * h0 * k1 / (2 * k2) * std::expm1(k2 * e * e);
    EXPECT_NEAR(term.energy(x), u, 1e-10 * u);
  }
}

TEST(TermFibreSprings, ZeroForceAndEnergyInCompressionContinuousAtRest) {
  WallMesh m = single_bond(0.2, 0.17, 0.5);
  FibreSprings term(m, {FibreLaw{996.6, 524.6}});
  for (double lam : {0.3, 0.8, 0.999999, 1.0}) {
    Positions x = m.X0;
    x(0, 1) = lam * 0.2;
    EXPECT_LT(forces(term, x).cwiseAbs().maxCoeff(), 1e-12); // exactly 0 below, O(ulp) at 1
    EXPECT_EQ(term.energy(x), 0.0);
  }
  Positions x = m.X0;
  x(0, 1) = 0.2 * (1.0 + 1e-9);
  EXPECT_LT(forces(term, x).cwiseAbs().maxCoeff(), 1e-6); // force -> 0 at lambda -> 1+
}

TEST(TermFibreSprings, NoOverflowAtStretch15WithK2_5246AndCheckReports) {
  WallMesh m = single_bond(0.2, 0.17, 0.5);
  FibreSprings term(m, {FibreLaw{996.6, 524.6}});
  for (double lam : {1.4, 1.5, 2.0, 5.0}) {
    Positions x = m.X0;
    x(0, 1) = lam * 0.2;
    const Positions f = forces(term, x);
    EXPECT_TRUE(f.allFinite()) << lam;
    EXPECT_TRUE(std::isfinite(term.energy(x))) << lam;
    EXPECT_TRUE(dense_hessian(term, x).allFinite()) << lam;
    EXPECT_TRUE(std::isfinite(term.stiffness_bound(x))) << lam;
    EXPECT_GT(-f(0, 1), 0.0);
    const double e = lam * lam - 1.0;
    if (524.6 * e * e > FibreSprings::exponent_cap()) {
      const auto msg = term.check(x);
      ASSERT_TRUE(msg.has_value()) << lam;
      EXPECT_NE(msg->find("particles 0, 1"), std::string::npos) << *msg;
    } else {
      EXPECT_FALSE(term.check(x).has_value()) << lam;
    }
  }
  // force keeps increasing monotonically through the cap
  double prev = 0.0;
  for (double lam = 1.3; lam < 1.7; lam += 0.005) {
    Positions x = m.X0;
    x(0, 1) = lam * 0.2;
    const double t = term.tension(x, 0);
    EXPECT_GT(t, prev) << lam;
    prev = t;
  }
}

TEST(TermFibreSprings, K2ZeroIsTheQuadraticLimit) {
  const double l0 = 0.5, d_f0 = 0.4, h0 = 0.3, k1 = 10.0;
  WallMesh m = single_bond(l0, d_f0, h0);
  FibreSprings term(m, {FibreLaw{k1, 0.0}});
  Positions x = m.X0;
  x(0, 1) = 1.3 * l0;
  const double e = 1.3 * 1.3 - 1.0;
  EXPECT_NEAR(term.energy(x), d_f0 * l0 * h0 * k1 * e * e / 2.0, 1e-14);
  EXPECT_NEAR(-forces(term, x)(0, 1), eq_2_11(k1, 0.0, l0, d_f0, h0, 1.3 * l0), 1e-12);
}

TEST(TermFibreSprings, ForceIsMinusEnergyGradientHessianThirdLawVirial) {
  WallMesh m = make_lattice(5, 5, 1.0, 0.4);
  perturb_reference(m, 0.1, 7);
  add_fibre_overlay(m, Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3));
  randomize_thickness(m, 0.2, 8);
  FibreSprings term(m, {FibreLaw{996.6, 5.0}});
  for (unsigned seed : {1u, 2u}) {
    // stretched so that most (not all) bonds are in tension
    const Positions x = perturbed(1.12 * m.X0, 0.05, seed);
    TermChecks c;
    c.hessian_step = 1e-7;
    expect_consistent_term(term, x, c, "seed " + std::to_string(seed));
  }
}

TEST(TermFibreSprings, ForceIsMinusEnergyGradientBeyondTheExponentCap) {
  WallMesh m = single_bond(0.2, 0.17, 0.5);
  FibreSprings term(m, {FibreLaw{996.6, 524.6}});
  Positions x = m.X0;
  x(0, 1) = 1.5 * 0.2;
  x(1, 1) = 0.01;
  EXPECT_LT(force_gradient_error(term, x, 1e-8), 1e-6);
  EXPECT_LT(hessian_error(term, x, 1e-9), 1e-5);
}

TEST(TermFibreSprings, ThrowsOnLawCountMismatch) {
  WallMesh m = single_bond(0.2, 0.17, 0.5);
  EXPECT_THROW(FibreSprings(m, {}), std::runtime_error);
}

/// The force loop's exponential is e^s to round-off: 700 bonds (several
/// blocks of the loop) with exponents s = k2 E^2 spread over [0, 300] (and a few beyond the cap,
/// where the force continues as e^cap (1 + s - cap)), against eq. 2.11 in long double with
/// expl. l0 = 1, so lambda^2 carries one rounding (relative eps); the tolerance is the
/// propagation of that rounding through E = lambda^2 - 1 and exp(k2 E^2), plus a few ulp.
TEST(TermFibreSprings, ManyBondsForcesMatchEq211InLongDoubleToRoundOff) {
  const int n_b = 700;
  const double k1 = 996.6, k2 = 524.6, d_f0 = 0.9, h0 = 0.43, cap = FibreSprings::exponent_cap();
  WallMesh m;
  m.X0.setZero(3, 2 * n_b);
  for (int b = 0; b < n_b; ++b) {
    m.X0(1, 2 * b) = m.X0(1, 2 * b + 1) = 3.0 * b; // parallel unit bonds along x
    m.X0(0, 2 * b + 1) = 1.0;
  }
  m.kind.assign(2 * n_b, ParticleKind::fibre);
  m.layer.assign(2 * n_b, 0);
  m.h0 = Eigen::VectorXd::Constant(2 * n_b, h0);
  m.triangle_h0.resize(0);
  FibreFamily fam;
  fam.name = "diagonal_plus";
  for (int b = 0; b < n_b; ++b) {
    fam.bonds.push_back({2 * b, 2 * b + 1});
    fam.d_f0.push_back(d_f0);
  }
  m.topology.fibre_families.push_back(fam);
  FibreSprings term(m, {FibreLaw{k1, k2}});
  Positions x = m.X0;
  const double e_max = std::sqrt(1.05 * cap / k2); // up to 5 % beyond the cap
  for (int b = 0; b < n_b; ++b)
    x(0, 2 * b + 1) = std::sqrt(1.0 + e_max * (b + 0.5) / n_b);
  const Positions f = forces(term, x);
  const long double eps = std::numeric_limits<double>::epsilon();
  int n_beyond = 0;
  for (int b = 0; b < n_b; ++b) {
    const long double lam = x(0, 2 * b + 1);
    const long double e = lam * lam - 1.0L, s = k2 * e * e;
    const long double g1 = s <= cap ? expl(s) : expl(static_cast<long double>(cap)) * (1 + s - cap);
    // phi'(l) = 2 k1 V0 lambda E g' / l0, V0 = d_f0 l0 h0; f_1 = -phi' (l = lambda, l0 = 1)
    const long double ref = 2.0L * k1 * d_f0 * h0 * lam * e * g1;
    const long double amp = 1.0L + (lam * lam / e) * (1.0L + 2.0L * std::min(s, (long double)cap));
    const long double tol = 8.0L * eps * amp * ref;
    EXPECT_NEAR(-f(0, 2 * b + 1), static_cast<double>(ref), static_cast<double>(tol))
        << "bond " << b << ", s = " << static_cast<double>(s);
    EXPECT_EQ(f(0, 2 * b), -f(0, 2 * b + 1));
    n_beyond += s > cap;
  }
  EXPECT_GT(n_beyond, 5); // the continuation beyond the cap is exercised
}
