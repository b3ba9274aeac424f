/// Tests of NeoHookeanMatrix: exactness against the incompressible neo-Hookean membrane under
/// homogeneous stretch, force = -grad U (FD), Hessian = -d f/dx (FD), third law, virial.
#include "term_test_support.h"

#include <mesowall/dpd/terms/neo_hookean_matrix.h>

#include <gtest/gtest.h>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

namespace {
constexpr double mu0 = 7.64, h0 = 0.43;

/// Homogeneous deformation: stretch lambda1 along the in-plane axis at angle phi, lambda2
/// across it, then an out-of-plane rigid rotation q and a translation.
Positions deform(const Positions& x0, double l1, double l2, double phi, const Eigen::Matrix3d& q) {
  const Eigen::Matrix3d r = rotation(Eigen::Vector3d::UnitZ(), phi);
  const Eigen::Matrix3d f = q * r * Eigen::Vector3d(l1, l2, 1.0).asDiagonal() * r.transpose();
  Positions x = f * x0;
  x.colwise() += Eigen::Vector3d(0.3, -1.2, 2.5);
  return x;
}

double reference_area(const WallMesh& m) {
  double a = 0.0;
  for (const auto& t : m.topology.triangles)
    a += 0.5 * (m.X0.col(t[1]) - m.X0.col(t[0])).cross(m.X0.col(t[2]) - m.X0.col(t[0])).norm();
  return a;
}

void expect_exact(const WallMesh& m) {
  NeoHookeanMatrix term(m, mu0);
  const double a0 = reference_area(m);
  const double lams[] = {0.4, 0.55, 0.8, 1.0, 1.25, 1.6, 2.0};
  const Eigen::Matrix3d qs[] = {Eigen::Matrix3d::Identity(),
                                rotation(Eigen::Vector3d(1.0, 2.0, 0.5), 1.1),
                                rotation(Eigen::Vector3d(0.0, 1.0, 0.0), M_PI / 2)};
  double worst = 0.0;
  int n = 0;
  for (double l1 : lams)
    for (double l2 : lams) {
      if (l1 == 1.0 && l2 == 1.0)
        continue;
      for (double phi : {0.0, 0.37, 1.2})
        for (const auto& q : qs) {
          const double ref =
              0.5 * mu0 * h0 * a0 * (l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2) - 3.0);
          const double e = term.energy(deform(m.X0, l1, l2, phi, q));
          worst = std::max(worst, std::abs(e - ref) / std::abs(ref));
          ++n;
        }
    }
  EXPECT_LT(worst, 1e-10) << "over " << n << " homogeneous deformations";
  // the reference state is stress free and has zero energy
  EXPECT_LT(std::abs(term.energy(m.X0)), 1e-12 * mu0 * h0 * a0);
  EXPECT_LT(forces(term, m.X0).cwiseAbs().maxCoeff(), 1e-12 * mu0 * h0);
}
} // namespace

TEST(TermNeoHookean, ExactUnderHomogeneousStretchRegularMesh) {
  expect_exact(make_lattice(7, 6, 1.0, h0));
}

TEST(TermNeoHookean, ExactUnderHomogeneousStretchPerturbedMesh) {
  WallMesh m = make_lattice(8, 7, 1.0, h0);
  perturb_reference(m, 0.18, 11);
  expect_exact(m);
}

TEST(TermNeoHookean, EquilateralInteriorEdgeWeightIsMuH0OverSqrt3) {
  WallMesh m = make_lattice(5, 5, 1.0, h0);
  NeoHookeanMatrix term(m, mu0);
  double kmax = 0.0;
  for (double k : term.spring_stiffness())
    kmax = std::max(kmax, k);
  EXPECT_NEAR(kmax, mu0 * h0 / std::sqrt(3.0), 1e-12);
}

TEST(TermNeoHookean, ForceIsMinusEnergyGradientOnPerturbedConfigurations) {
  WallMesh m = make_lattice(6, 6, 1.0, h0);
  perturb_reference(m, 0.15, 3);
  randomize_thickness(m, 0.3, 4);
  NeoHookeanMatrix term(m, mu0);
  for (unsigned seed : {1u, 2u, 3u}) {
    const Positions x = perturbed(1.3 * m.X0, 0.15, seed);
    EXPECT_LT(force_gradient_error(term, x, 1e-5), 1e-6) << "seed " << seed;
  }
}

TEST(TermNeoHookean, HessianMatchesFiniteDifferenceOfForces) {
  WallMesh m = make_lattice(5, 4, 1.0, h0);
  perturb_reference(m, 0.15, 5);
  NeoHookeanMatrix term(m, mu0);
  const Positions x = perturbed(m.X0, 0.2, 9);
  double asym = 1.0;
  EXPECT_LT(hessian_error(term, x, 1e-6, &asym), 1e-6);
  EXPECT_LT(asym, 1e-12);
  EXPECT_GE(term.stiffness_bound(x), max_diagonal_block_eigenvalue(dense_hessian(term, x)));
}

TEST(TermNeoHookean, NewtonThirdLawAndVirial) {
  WallMesh m = make_lattice(6, 5, 1.0, h0);
  NeoHookeanMatrix term(m, mu0);
  const Positions x = perturbed(m.X0, 0.25, 21);
  double fr, tr;
  net_force_torque(term, x, fr, tr);
  EXPECT_LT(fr, 1e-13);
  EXPECT_LT(tr, 1e-13);
  EXPECT_LT(virial_error(term, x), 1e-12);
}

TEST(TermNeoHookean, CheckReportsCollapsedTriangle) {
  WallMesh m = make_lattice(3, 3, 1.0, h0);
  NeoHookeanMatrix term(m, mu0);
  Positions x = m.X0;
  EXPECT_FALSE(term.check(x).has_value());
  const auto& t = m.topology.triangles[0];
  x.col(t[2]) = 0.5 * (x.col(t[0]) + x.col(t[1])); // degenerate
  const auto msg = term.check(x);
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find("triangle 0"), std::string::npos) << *msg;
}

TEST(TermNeoHookean, ExactWithPerTriangleThickness) {
  WallMesh m = make_lattice(6, 6, 1.0, h0);
  perturb_reference(m, 0.15, 2);
  randomize_thickness(m, 0.4, 3);
  NeoHookeanMatrix term(m, mu0);
  double a0h0 = 0.0;
  for (std::size_t t = 0; t < m.topology.triangles.size(); ++t) {
    const auto& v = m.topology.triangles[t];
    a0h0 += m.triangle_h0[static_cast<Eigen::Index>(t)] * 0.5 *
            (m.X0.col(v[1]) - m.X0.col(v[0])).cross(m.X0.col(v[2]) - m.X0.col(v[0])).norm();
  }
  for (double l1 : {0.5, 1.7})
    for (double l2 : {0.6, 1.9}) {
      const double ref = 0.5 * mu0 * a0h0 * (l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2) - 3.0);
      const double e = term.energy(deform(m.X0, l1, l2, 0.4, Eigen::Matrix3d::Identity()));
      EXPECT_NEAR(e, ref, 1e-10 * std::abs(ref));
    }
}

TEST(TermNeoHookean, VirialMembraneStressIsIncompressibleNeoHookeanAtFiniteStretch) {
  // Cauchy-Born: on the interior window of a regular lattice under x = F X with
  // F = diag(l1, l2), -virial / current area = membrane tension mu0 h0 l3 (l_i^2 - l3^2),
  // l3 = 1/(l1 l2) (incompressible plane-stress neo-Hookean, sigma_ii h with h = h0 l3).
  const double a = 0.3;
  WallMesh m = make_lattice(20, 20, a, h0);
  NeoHookeanMatrix term(m, mu0);
  int n_w = 0;
  const Eigen::VectorXd w = interior_window(m, n_w);
  for (double l1 : {0.7, 1.0, 1.5})
    for (double l2 : {0.8, 1.3, 2.0}) {
      const Positions x = Eigen::Vector3d(l1, l2, 1.0).asDiagonal() * m.X0;
      Eigen::Matrix3d v = Eigen::Matrix3d::Zero();
      term.add_virial(x, w, v);
      const double area = n_w * std::sqrt(3.0) / 2.0 * a * a * l1 * l2;
      const double l3 = 1.0 / (l1 * l2);
      const double t1 = mu0 * h0 * l3 * (l1 * l1 - l3 * l3);
      const double t2 = mu0 * h0 * l3 * (l2 * l2 - l3 * l3);
      EXPECT_NEAR(-v(0, 0) / area, t1, 1e-10 * mu0 * h0) << l1 << " " << l2;
      EXPECT_NEAR(-v(1, 1) / area, t2, 1e-10 * mu0 * h0) << l1 << " " << l2;
      EXPECT_NEAR(v(0, 1), 0.0, 1e-10 * mu0 * h0 * area);
    }
}
