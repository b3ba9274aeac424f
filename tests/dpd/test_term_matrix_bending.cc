/// Tests of MatrixBending (the stabilising hinge bending of the matrix surface): closed-form
/// hinge energy, stress-free reference and rigid-motion invariance, exact chord angles and the
/// plate's cylindrical bending energy D/(2R^2), force = -grad U (FD), Hessian = -d f/dx (FD), third law, check(),
/// and that a scene has the term only when its stiffness is positive.
#include "scene_test_support.h"
#include "term_test_support.h"

#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/terms/matrix_bending.h>

#include <gtest/gtest.h>

#include <map>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

namespace {
constexpr double h0 = 0.43;
constexpr double D = 0.37; // mN mm, arbitrary

/// Two triangles on the edge (0,0,0)-(1,0,0): vertex k = (0.4, 0.9, 0) and vertex l folded out
/// of the plane by `fold` about the edge (flat for fold = 0).
WallMesh hinge_mesh() {
  WallMesh m;
  m.X0.setZero(3, 4);
  m.X0.col(0) << 0.0, 0.0, 0.0;
  m.X0.col(1) << 1.0, 0.0, 0.0;
  m.X0.col(2) << 0.4, 0.9, 0.0;
  m.X0.col(3) << 0.7, -0.8, 0.0;
  m.topology.triangles = {{0, 1, 2}, {1, 0, 3}};
  m.kind.assign(4, ParticleKind::matrix);
  m.layer.assign(4, 0);
  m.h0 = Eigen::VectorXd::Constant(4, h0);
  m.triangle_h0 = Eigen::VectorXd::Constant(2, h0);
  return m;
}

Positions fold(const Positions& x0, double angle) {
  Positions x = x0;
  const Eigen::Matrix3d r = rotation(Eigen::Vector3d::UnitX(), angle);
  x.col(3) = r * x0.col(3);
  return x;
}
} // namespace

TEST(TermMatrixBending, SingleHingeEnergyIsKappaOneMinusCosOfTheFoldAngle) {
  const WallMesh m = hinge_mesh();
  MatrixBending term(m, D);
  ASSERT_EQ(term.hinges().size(), 1u);
  // kappa = D |e|^2 / (A1 + A2), |e| = 1, A1 = 0.45, A2 = 0.4
  EXPECT_NEAR(term.hinge_stiffness()[0], D / 0.85, 1e-14);
  for (double a : {-2.5, -0.3, 1e-3, 0.1, 0.7, 2.0, 3.0}) {
    const double ref = D / 0.85 * (1.0 - std::cos(a));
    EXPECT_NEAR(term.energy(fold(m.X0, a)), ref, 1e-13 * std::max(1.0, ref)) << "fold " << a;
    EXPECT_NEAR(std::abs(term.dihedral_angle(fold(m.X0, a), 0)), std::abs(a), 1e-12);
  }
}

TEST(TermMatrixBending, PrismTubeHingeCountReferenceStressFreeAndRigidMotionsFree) {
  const int nt = 9, nz = 5;
  const WallMesh m = make_prism_tube(nt, nz, 2.0, 0.8, h0);
  MatrixBending term(m, D);
  // edges: nt nz circumferential + 2 nt (nz - 1) axial and diagonal; 2 nt on the end rings
  EXPECT_EQ(static_cast<int>(term.hinges().size()), nt * nz + 2 * nt * (nz - 1) - 2 * nt);
  const double scale = D; // energy unit
  EXPECT_LT(std::abs(term.energy(m.X0)), 1e-14 * scale);
  EXPECT_LT(forces(term, m.X0).cwiseAbs().maxCoeff(), 1e-13 * D);
  // a rigid motion and a uniform scaling keep every dihedral angle
  Positions x = rotation(Eigen::Vector3d(0.3, -1.0, 2.0), 0.9) * (1.7 * m.X0);
  x.colwise() += Eigen::Vector3d(1.0, 2.0, -3.0);
  EXPECT_LT(std::abs(term.energy(x)), 1e-13 * scale);
  EXPECT_LT(forces(term, x).cwiseAbs().maxCoeff(), 1e-12 * D);
  // curved reference: the circumferential-strip hinges have a non-zero rest angle
  double max_phi0 = 0.0;
  for (double p : term.rest_angle())
    max_phi0 = std::max(max_phi0, std::abs(p));
  EXPECT_GT(max_phi0, 0.3);
}

namespace {
/// The lattice wrapped onto a cylinder of radius R whose axis lies in the sheet plane at
/// axis_angle from the y axis (arc length across the axis preserved).
Positions wrap_on_cylinder(const Positions& x0, double radius, double axis_angle) {
  const Eigen::Vector3d axis(std::sin(axis_angle), std::cos(axis_angle), 0.0);
  const Eigen::Vector3d across(std::cos(axis_angle), -std::sin(axis_angle), 0.0);
  Positions x = x0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    const double s = x0.col(i).dot(across), t = x0.col(i).dot(axis);
    x.col(i) = t * axis + radius * std::sin(s / radius) * across +
               radius * (1.0 - std::cos(s / radius)) * Eigen::Vector3d::UnitZ();
  }
  return x;
}
} // namespace

TEST(TermMatrixBending, LatticeRowsAsGeneratricesGiveTheExactChordAngles) {
  // Axis along x: every lattice row (spacing dy = a sqrt(3)/2) is a generatrix, so each strip
  // between two rows is flat (the diagonal hinges stay at 0) and the hinge on each interior row
  // edge has the central angle dy/R. Exactly U = (nx-1)(ny-2) kappa (1 - cos(dy/R)),
  // kappa = D a^2 / (2 A_t) = 2 D / sqrt(3).
  const int nx = 9, ny = 7;
  const double a = 1.0, radius = 3.0, dy = a * std::sqrt(3.0) / 2.0;
  const WallMesh m = make_lattice(nx, ny, a, h0);
  MatrixBending term(m, D);
  const double u = term.energy(wrap_on_cylinder(m.X0, radius, M_PI / 2));
  const double ref = (nx - 1) * (ny - 2) * 2.0 * D / std::sqrt(3.0) * (1.0 - std::cos(dy / radius));
  EXPECT_NEAR(u, ref, 1e-12 * ref);
}

TEST(TermMatrixBending, FlatLatticeBentOntoCylinderStoresPlateEnergyDOver2RSquared) {
  // The plate in cylindrical bending stores D/(2R^2) per area. Each hinge stands for the area
  // (A1 + A2)/3 (= a^2 sqrt(3)/6 on the equilateral lattice); the hinge sum reproduces the plate
  // value for every orientation of the axis, up to the patch boundary (O(a/L)) and O((a/R)^2).
  const double a = 1.0, radius = 40.0;
  const WallMesh m = make_lattice(30, 30, a, h0);
  MatrixBending term(m, D);
  const double area = term.hinges().size() * a * a * std::sqrt(3.0) / 6.0;
  const double plate = D / (2.0 * radius * radius);
  for (double axis_angle : {0.0, 0.3, 0.6, M_PI / 2}) {
    const double u = term.energy(wrap_on_cylinder(m.X0, radius, axis_angle));
    EXPECT_NEAR(u / area, plate, 0.02 * plate) << "axis angle " << axis_angle;
  }
}

TEST(TermMatrixBending, ForceHessianThirdLawAndStiffnessBoundOnPerturbedConfigurations) {
  expect_consistent_surface_term<MatrixBending>(D);
}

TEST(TermMatrixBending, CheckNamesTheHingeOfADegenerateTriangle) {
  const WallMesh m = hinge_mesh();
  MatrixBending term(m, D);
  EXPECT_FALSE(term.check(m.X0).has_value());
  Positions x = m.X0;
  x.col(2) << 0.5, 0.0, 0.0; // vertex k on the edge
  const auto msg = term.check(x);
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find("matrix_bending: hinge 0"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("opposite particles 2, 3"), std::string::npos) << *msg;
  EXPECT_THROW(MatrixBending(m, -1.0), std::runtime_error);
}

TEST(TermMatrixBending, SceneHasTheTermOnlyWithPositiveStiffness) {
  SceneConfig c = test::matrix_only_table1_tube();
  EXPECT_FALSE(test::has_term(build_scene(c), "matrix_bending"));
  c.matrix.bending_stiffness = 0.01;
  EXPECT_TRUE(test::has_term(build_scene(c), "matrix_bending"));
}
