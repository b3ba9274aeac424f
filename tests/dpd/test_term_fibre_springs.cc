/// Tests of FibreSprings: eq. 2.11 under uniaxial stretch (written independently here), tension
/// only, exponent guard (no inf/NaN at stretch 1.5 with k2 = 524.6), k2 = 0 limit, FD checks.
#include "term_test_support.h"

#include <mesowall/dpd/terms/fibre_springs.h>

#include <gtest/gtest.h>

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
