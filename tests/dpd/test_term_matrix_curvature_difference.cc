/// Tests of MatrixCurvatureDifference (the stabiliser that penalises differences of the dihedral
/// angles of translated edges): pairs are translates on the lattice; zero energy and force under
/// every homogeneous deformation of a flat lattice and under uniform radial/axial stretch and
/// twist of the table-1 tube mesh (where the hinge bending term is not zero); a ring corrugation
/// and a single node out of the surface cost energy (quadratic in the amplitude); force = -grad U
/// (FD), Hessian = -d f/dx (FD), stiffness bound, third law, orientation check, scene selection.
#include "scene_test_support.h"
#include "term_test_support.h"

#include <mesowall/dpd/mesh/tube.h>
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/terms/matrix_bending.h>
#include <mesowall/dpd/terms/matrix_curvature_difference.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <tuple>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

namespace {
constexpr double h0 = 0.43;
constexpr double D = 0.37; // mN mm, arbitrary

/// The table-1 matrix mesh (20 particles per ring, 13 staggered rings, R = 4.745 mm).
WallMesh table1_tube() {
  return make_tube(table1_tube_geometry(), fibres(30.0, 0.0, FibreConfig::Layout::none));
}

/// x = diag(lt, lt, lz) X0 followed by a twist of `twist` rad per mm about the z axis.
Positions stretch_and_twist(const Positions& x0, double lt, double lz, double twist) {
  Positions x = x0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    const double c = std::cos(twist * x0(2, i)), s = std::sin(twist * x0(2, i));
    x(0, i) = lt * (c * x0(0, i) - s * x0(1, i));
    x(1, i) = lt * (s * x0(0, i) + c * x0(1, i));
    x(2, i) = lz * x0(2, i);
  }
  return x;
}
} // namespace

TEST(TermMatrixCurvatureDifference, PairsAreTranslatedEdgesOfTheFlatLattice) {
  const WallMesh m = make_lattice(8, 7, 1.0, h0);
  MatrixCurvatureDifference term(m, D);
  ASSERT_FALSE(term.pairs().empty());
  for (const auto& p : term.pairs()) {
    const auto& a = term.hinges()[static_cast<std::size_t>(p[0])];
    const auto& b = term.hinges()[static_cast<std::size_t>(p[1])];
    const Eigen::Vector3d ea = m.X0.col(a[1]) - m.X0.col(a[0]);
    const Eigen::Vector3d eb = m.X0.col(b[1]) - m.X0.col(b[0]);
    EXPECT_LT(std::min((ea - eb).norm(), (ea + eb).norm()), 1e-12); // equal up to direction
    EXPECT_NE(p[0], p[1]);
  }
  // kappa = D/2 (|e|^2/A + |e|^2/A) with A = 2 (sqrt(3)/4) for unit equilateral triangles
  for (double k : term.pair_stiffness())
    EXPECT_NEAR(k, D * 2.0 / std::sqrt(3.0), 1e-13);
}

TEST(TermMatrixCurvatureDifference, HomogeneousDeformationsOfAFlatLatticeCostNothing) {
  const WallMesh m = make_lattice(9, 8, 1.0, h0);
  MatrixCurvatureDifference term(m, D);
  for (unsigned seed : {1u, 2u, 3u}) {
    std::srand(seed);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F.block<2, 2>(0, 0) = Eigen::Matrix2d::Identity() + 0.4 * Eigen::Matrix2d::Random();
    const Positions x = rotation(Eigen::Vector3d(1.0, 0.3 * seed, -0.5), 0.7 * seed) * F * m.X0;
    EXPECT_LT(std::abs(term.energy(x)), 1e-13 * D);
    EXPECT_LT(forces(term, x).cwiseAbs().maxCoeff(), 1e-12 * D);
  }
}

TEST(TermMatrixCurvatureDifference, UniformStretchAndTwistOfTheTubeCostNothingUnlikeHingeBending) {
  const WallMesh m = table1_tube();
  MatrixCurvatureDifference term(m, D);
  MatrixBending hinge(m, D);
  for (const auto& [lt, lz, tw] : {std::tuple{1.0, 1.0, 0.0}, std::tuple{1.5, 0.4, 0.0},
                                  std::tuple{2.0, 0.3, 0.02}, std::tuple{0.8, 1.6, -0.05}}) {
    const Positions x = stretch_and_twist(m.X0, lt, lz, tw);
    const double scale = D * static_cast<double>(term.pairs().size());
    EXPECT_LT(std::abs(term.energy(x)), 1e-12 * scale) << lt << " " << lz << " " << tw;
    EXPECT_LT(forces(term, x).cwiseAbs().maxCoeff(), 1e-10 * D) << lt << " " << lz << " " << tw;
    if (lt != 1.0) // the hinge term resists the change of curvature: this is its bias
      EXPECT_GT(hinge.energy(x), 1e-4 * D * static_cast<double>(hinge.hinges().size()));
  }
}

TEST(TermMatrixCurvatureDifference, CorrugationAndASingleNodeOutOfTheSurfaceCostEnergy) {
  const WallMesh m = table1_tube();
  MatrixCurvatureDifference term(m, D);
  const int n_theta = 20;
  // rings of alternating radius: the pattern that pairs along lattice lines would not see
  auto corrugate = [&](double amp) {
    Positions x = m.X0;
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      const double f = 1.0 + ((i / n_theta) % 2 ? amp : -amp);
      x(0, i) *= f;
      x(1, i) *= f;
    }
    return x;
  };
  const double u1 = term.energy(corrugate(1e-3)), u2 = term.energy(corrugate(2e-3));
  EXPECT_GT(u1, 0.0);
  EXPECT_NEAR(u2 / u1, 4.0, 0.02); // quadratic in the amplitude
  // one interior node pushed out radially
  Positions x = m.X0;
  const int node = 6 * n_theta + 3;
  x.col(node) *= 1.01;
  EXPECT_GT(term.energy(x), 0.0);
  EXPECT_GT(forces(term, x).col(node).norm(), 0.0);
}

TEST(TermMatrixCurvatureDifference, ForceHessianThirdLawAndStiffnessBoundOnPerturbedConfigurations) {
  expect_consistent_surface_term<MatrixCurvatureDifference>(D);
}

TEST(TermMatrixCurvatureDifference, RejectsInconsistentOrientationAndNegativeStiffness) {
  WallMesh m = make_lattice(4, 4, 1.0, h0);
  EXPECT_THROW(MatrixCurvatureDifference(m, -1.0), std::runtime_error);
  auto& t = m.topology.triangles[3];
  std::swap(t[0], t[1]); // one triangle turned over
  try {
    MatrixCurvatureDifference term(m, D);
    FAIL() << "no error for an inconsistently oriented mesh";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not consistently oriented"), std::string::npos)
        << e.what();
  }
  const WallMesh ok = make_lattice(4, 4, 1.0, h0);
  MatrixCurvatureDifference term(ok, D);
  Positions x = ok.X0;
  const auto& h = term.hinges()[0];
  x.col(h[2]) = 0.5 * (x.col(h[0]) + x.col(h[1])); // opposite vertex on the edge
  const auto msg = term.check(x);
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find("matrix_curvature_difference: hinge 0"), std::string::npos) << *msg;
}

TEST(TermMatrixCurvatureDifference, SceneHasTheTermOnlyWithPositiveStiffness) {
  SceneConfig c = test::matrix_only_table1_tube();
  EXPECT_FALSE(test::has_term(build_scene(c), "matrix_curvature_difference"));
  c.matrix.curvature_difference_stiffness = 0.01;
  EXPECT_TRUE(test::has_term(build_scene(c), "matrix_curvature_difference"));
}
