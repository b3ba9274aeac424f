// The dispersed fibre springs against their definition: kappa = 0 is the HGO fibre spring, and in
// every homogeneous state each bond's invariant is the continuum's GOH E = kappa (I1 - 3) +
// (1 - 3 kappa)(I4 - 1), computed here from the deformation gradient (conventions §2). The
// finite-difference checks of forces, Hessian and virial are in test_term_harness.cc.
#include "term_test_support.h"

#include <mesowall/dpd/terms/dispersed_fibre_springs.h>
#include <mesowall/dpd/terms/fibre_springs.h>

#include <gtest/gtest.h>

namespace mesowall::dpd::test {
namespace {

TEST(TermDispersedFibres, KappaZeroIsTheHgoFibreSpring) {
  WallMesh m = make_lattice(5, 5, 1.0, 0.4);
  perturb_reference(m, 0.1, 3);
  add_fibre_overlay(m, Eigen::Vector3d(0.5, 0.2, 0.3));
  const std::vector<FibreLaw> laws{FibreLaw{996.6, 5.0}};
  const FibreSprings hgo(m, laws);
  const DispersedFibreSprings dispersed(m, laws, 0.0);
  for (unsigned seed : {1u, 2u}) {
    const Positions x = perturbed(1.1 * m.X0, 0.05, seed);
    EXPECT_NEAR(dispersed.energy(x), hgo.energy(x), 1e-12 * hgo.energy(x));
    const Positions fa = forces(dispersed, x), fb = forces(hgo, x);
    EXPECT_LT((fa - fb).norm(), 1e-12 * fb.norm());
    for (std::size_t b = 0; b < hgo.n_bonds(); b += 5)
      EXPECT_NEAR(dispersed.tension(x, b), hgo.tension(x, b), 1e-9 * (1 + hgo.tension(x, b)));
  }
}

TEST(TermDispersedFibres, HomogeneousStatesGiveTheContinuumInvariant) {
  WallMesh m = make_lattice(6, 6, 1.0, 0.4);
  perturb_reference(m, 0.15, 5); // irregular triangles: the invariant must not depend on shape
  add_fibre_overlay(m, Eigen::Vector3d(0.2, 0.3, 0.5));
  for (const double kappa : {0.05, 0.2, 1.0 / 3.0}) {
    const DispersedFibreSprings t(m, std::vector<FibreLaw>{FibreLaw{100.0, 2.0}}, kappa);
    // in-plane F (then rotated out of the plane), incompressible thickness stretch 1/det
    Eigen::Matrix3d f2 = Eigen::Matrix3d::Identity();
    f2.topLeftCorner<2, 2>() << 1.3, 0.2, -0.1, 0.9;
    const Eigen::Matrix3d q = rotation(Eigen::Vector3d(1.0, 2.0, 0.5), 0.7);
    const Positions x = q * f2 * m.X0;
    const Eigen::Matrix2d c = f2.topLeftCorner<2, 2>().transpose() * f2.topLeftCorner<2, 2>();
    const double l3 = 1.0 / f2.topLeftCorner<2, 2>().determinant();
    const double i1 = c.trace() + l3 * l3;
    const auto& fam = m.topology.fibre_families[0];
    for (std::size_t b = 0; b < t.n_bonds(); ++b) {
      Eigen::Vector3d a = m.X0.col(fam.bonds[b][1]) - m.X0.col(fam.bonds[b][0]);
      a.normalize();
      const double i4 = a.head<2>().dot(c * a.head<2>());
      const double e = kappa * (i1 - 3.0) + (1.0 - 3.0 * kappa) * (i4 - 1.0);
      EXPECT_NEAR(t.invariant(x, b), e, 1e-12) << "kappa " << kappa << " bond " << b;
    }
  }
}

} // namespace
} // namespace mesowall::dpd::test
