/// Tests of FibreMatrixBinding (eqs. 2.2-2.3).
#include "term_test_support.h"

#include <mesowall/dpd/terms/fibre_matrix_binding.h>

#include <gtest/gtest.h>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

TEST(TermBinding, ZeroAtReferenceAndEq23ForceOnDisplacedFibreParticle) {
  WallMesh m = make_lattice(4, 4, 1.0, 0.4);
  const Eigen::Vector3d b(0.2, 0.5, 0.3);
  const int f0 = add_fibre_overlay(m, b);
  const double k = 1e4 * 7.64 * 0.4;
  FibreMatrixBinding term(m, k);
  EXPECT_LT(term.energy(m.X0), 1e-20 * k);
  EXPECT_LT(forces(term, m.X0).cwiseAbs().maxCoeff(), 1e-9);
  // lift one fibre particle by d along z: f = -k d on it, +k b_i d on the triangle's vertices
  Positions x = m.X0;
  const double d = 1e-3;
  x(2, f0) += d;
  const Positions f = forces(term, x);
  EXPECT_NEAR(f(2, f0), -k * d, 1e-12 * k);
  const auto& t = m.topology.triangles[0];
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(f(2, t[a]), k * b[a] * d, 1e-12 * k);
  EXPECT_NEAR(term.energy(x), 0.5 * k * d * d, 1e-15 * k);
  EXPECT_NEAR(term.max_distance(x), d, 1e-15);
}

TEST(TermBinding, ForceIsMinusEnergyGradientHessianThirdLawVirial) {
  WallMesh m = make_lattice(4, 5, 1.0, 0.4);
  perturb_reference(m, 0.1, 2);
  add_fibre_overlay(m, Eigen::Vector3d(0.6, 0.1, 0.3));
  FibreMatrixBinding term(m, 3e4);
  for (unsigned seed : {4u, 5u}) {
    const Positions x = perturbed(m.X0, 0.1, seed);
    TermChecks c;
    c.asymmetry = 1e-14;
    c.bound_slack = 1e-12;
    expect_consistent_term(term, x, c, "seed " + std::to_string(seed));
  }
}

// set_stiffness (the quasi-static run's raise of a binding that slides): the term is the one
// built with the new k_mf, forces, energy, Hessian and stiffness bound alike.
TEST(TermBinding, SetStiffnessGivesTheTermBuiltWithThatStiffness) {
  WallMesh m = make_lattice(4, 5, 1.0, 0.4);
  perturb_reference(m, 0.1, 2);
  add_fibre_overlay(m, Eigen::Vector3d(0.6, 0.1, 0.3));
  FibreMatrixBinding raised(m, 3e4);
  raised.set_stiffness(7.5e5);
  const FibreMatrixBinding built(m, 7.5e5);
  EXPECT_DOUBLE_EQ(raised.stiffness(), 7.5e5);
  const Positions x = perturbed(m.X0, 0.1, 6);
  EXPECT_NEAR(raised.energy(x), built.energy(x), 1e-12 * built.energy(x));
  EXPECT_LT((forces(raised, x) - forces(built, x)).cwiseAbs().maxCoeff(),
            1e-12 * forces(built, x).cwiseAbs().maxCoeff());
  EXPECT_NEAR(raised.stiffness_bound(x), built.stiffness_bound(x),
              1e-12 * built.stiffness_bound(x));
  TermChecks c;
  c.asymmetry = 1e-14;
  c.bound_slack = 1e-12;
  expect_consistent_term(raised, x, c, "raised");
  EXPECT_THROW(raised.set_stiffness(0.0), std::invalid_argument);
}
