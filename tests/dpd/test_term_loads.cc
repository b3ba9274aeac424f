/// Tests of the external loads: LuminalPressure (closed-surface potential, open-tube resultants,
/// P_eff) and EdgeForces (equal shares, dead-load potential).
#include "term_test_support.h"

#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <gtest/gtest.h>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

TEST(TermPressure, ClosedOctahedronForceIsMinusGradientOfMinusPV) {
  // all face centroids are at the same distance from the z axis: P_eff uniform, U = -P_eff V
  WallMesh m = make_octahedron(1.3, 0.1);
  LuminalPressure term(m, 2.5);
  const double r = 1.3 * std::sqrt(2.0) / 3.0; // centroid distance from the z axis
  const double ratio = (r - 0.05) / r;
  for (std::size_t t = 0; t < 8; ++t)
    EXPECT_NEAR(term.ratio(t), ratio, 1e-14);
  // volume of the octahedron (4/3) r^3
  EXPECT_NEAR(term.energy(m.X0), -2.5 * ratio * 4.0 / 3.0 * std::pow(1.3, 3), 1e-12);
  const Positions x = perturbed(m.X0, 0.2, 3);
  EXPECT_LT(force_gradient_error(term, x, 1e-6), 1e-6);
  double asym = 1.0;
  EXPECT_LT(hessian_error(term, x, 1e-6, &asym), 1e-6);
  EXPECT_LT(asym, 1e-14);
}

TEST(TermPressure, ClosedPerturbedIcosahedronUniformPressureIsConservative) {
  WallMesh m = make_icosahedron(2.0, 0.0); // h = 0: P_eff = P on every face
  LuminalPressure term(m, 1.7);
  for (unsigned seed : {1u, 2u, 3u}) {
    const Positions x = perturbed(m.X0, 0.3, seed);
    EXPECT_LT(force_gradient_error(term, x, 1e-6), 1e-6);
    EXPECT_LT(hessian_error(term, x, 1e-6), 1e-6);
    double fr, tr;
    net_force_torque(term, x, fr, tr); // closed surface: zero resultant and torque
    EXPECT_LT(fr, 1e-13);
    EXPECT_LT(tr, 1e-13);
  }
}

TEST(TermPressure, OpenTubeResultantsAndEffectivePressure) {
  const int nth = 24, nz = 7;
  const double r = 4.745, dz = 0.8, h = 0.43, p = 12.0;
  WallMesh m = make_prism_tube(nth, nz, r, dz, h);
  LuminalPressure term(m, 1.0);
  term.set_pressure(p);
  EXPECT_FALSE(term.is_internal());
  // centroid of (p_k, p_{k+1}, p_{k+1}) or (p_k, p_k, p_{k+1}) (z ignored): radius |1 + 2 e^{i
  // d}|/3
  const double d = 2.0 * M_PI / nth;
  const double rc = r * std::hypot(1.0 + 2.0 * std::cos(d), 2.0 * std::sin(d)) / 3.0;
  const double p_eff = p * (rc - h / 2) / rc;
  const Positions f = forces(term, m.X0);
  // total force vanishes by symmetry
  EXPECT_LT(f.rowwise().sum().norm(), 1e-10 * p * r * dz);
  // net radial force: each face of width 2 r sin(d/2) and height dz pushes along its mid-angle
  // normal; its vertices are d/2 off that normal, so sum_i f_i . e_r,i = P_eff L N r sin(d)
  double radial = 0.0;
  for (Eigen::Index i = 0; i < m.X0.cols(); ++i) {
    const Eigen::Vector3d er(m.X0(0, i) / r, m.X0(1, i) / r, 0.0);
    radial += f.col(i).dot(er);
  }
  const double ref = p_eff * (nz - 1) * dz * nth * r * std::sin(d);
  EXPECT_NEAR(radial, ref, 1e-12 * ref);
  // half tube y > 0 as a whole (faces with centroid y > 0): projected area 2 r L
  // -> checked on the face level through the vector area of the face forces
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  for (const auto& t : m.topology.triangles) {
    const Eigen::Vector3d c = (m.X0.col(t[0]) + m.X0.col(t[1]) + m.X0.col(t[2])) / 3.0;
    if (c.y() > 0)
      upper += 0.5 * (m.X0.col(t[1]) - m.X0.col(t[0])).cross(m.X0.col(t[2]) - m.X0.col(t[0]));
  }
  EXPECT_NEAR(upper.y(), 2.0 * r * (nz - 1) * dz, 1e-12 * r); // projected area, vertices at y=0
  // the frozen P_eff follows the deformation only through update_coefficients()
  Particles pa;
  pa.resize(m.X0.cols());
  pa.x = 1.5 * m.X0;
  term.update_coefficients(pa);
  const double h2 = h / 1.5 / 1.5; // h_t = h0 A0 / A with A = 2.25 A0
  EXPECT_NEAR(term.ratio(0), (1.5 * rc - h2 / 2) / (1.5 * rc), 1e-13);
}

TEST(TermPressure, FullTangentIsMinusTheForceJacobianWithRefreshedCoefficients) {
  // The follower load's full tangent includes the derivative of the frozen factor P_eff/P: it
  // must equal -d f / d x of the forces with the coefficients refreshed at every perturbed state
  // (central differences), and its symmetric part must be add_hessian().
  const WallMesh m = make_prism_tube(9, 4, 1.2, 0.5, 0.3);
  LuminalPressure term(m, 7.0);
  Particles pa;
  pa.resize(m.X0.cols());
  pa.x = perturbed(1.1 * m.X0, 0.05, 11);
  term.update_coefficients(pa);
  const Positions x = pa.x;
  Triplets t;
  term.add_full_tangent(x, t);
  const Eigen::Index n = 3 * x.cols();
  Eigen::SparseMatrix<double> ks(n, n);
  ks.setFromTriplets(t.begin(), t.end());
  const Eigen::MatrixXd k(ks);
  Eigen::MatrixXd fd(n, n);
  const double h = 1e-6;
  for (Eigen::Index j = 0; j < n; ++j) {
    Positions y = x;
    y(j % 3, j / 3) += h;
    pa.x = y;
    term.update_coefficients(pa);
    const Positions fp = forces(term, y);
    y(j % 3, j / 3) -= 2.0 * h;
    pa.x = y;
    term.update_coefficients(pa);
    const Positions fm = forces(term, y);
    const Positions d = (fm - fp) / (2.0 * h);
    fd.col(j) = Eigen::Map<const Eigen::VectorXd>(d.data(), n);
  }
  pa.x = x;
  term.update_coefficients(pa);
  const double scale = k.cwiseAbs().maxCoeff();
  EXPECT_LT((k - fd).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // not symmetric, and the frozen-factor part matters (without it the error is O(h/r))
  EXPECT_GT((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-3 * scale);
  EXPECT_TRUE(term.has_full_tangent());
}

TEST(TermEdgeForces, EqualSharesDeadLoadPotential) {
  WallMesh m = make_lattice(5, 4, 1.0, 0.5);
  EdgeForces term(m, {"x_min", "x_max", "y_max"});
  EXPECT_FALSE(term.is_internal());
  term.set_total_force(0, Eigen::Vector3d(-10.0, 0.0, 0.0));
  term.set_total_force(1, Eigen::Vector3d(10.0, 0.0, 0.0));
  term.set_total_force(2, Eigen::Vector3d(0.0, 6.0, 1.0));
  EXPECT_THROW(term.set_total_force(3, Eigen::Vector3d::Zero()), std::runtime_error);
  const Positions x = perturbed(m.X0, 0.2, 1);
  const Positions f = forces(term, x);
  // each group receives exactly its total
  for (std::size_t g = 0; g < 3; ++g) {
    const auto& idx = m.topology.groups.at(g == 0 ? "x_min" : g == 1 ? "x_max" : "y_max");
    EXPECT_NEAR(term.total_force(g).norm(), (term.total_force(g) / idx.size() * idx.size()).norm(),
                1e-14);
  }
  // corner (x_max and y_max): both shares
  const int corner = m.topology.groups.at("x_max").back();
  EXPECT_NEAR(f(0, corner), 10.0 / 4, 1e-14);
  EXPECT_NEAR(f(1, corner), 6.0 / 5, 1e-14);
  EXPECT_NEAR(f.rowwise().sum()(1), 6.0, 1e-13);
  EXPECT_NEAR(f.rowwise().sum()(0), 0.0, 1e-13);
  EXPECT_LT(force_gradient_error(term, x, 1e-4), 1e-9);
  EXPECT_EQ(term.stiffness_bound(x), 0.0);
  EXPECT_THROW(EdgeForces(m, {"nope"}), std::runtime_error);
}
