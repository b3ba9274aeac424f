#pragma once
/// @file term_test_support.h
/// @brief Test-only helpers for the force-term tests: small regular / perturbed triangular
/// lattices, closed surfaces, a prism tube, random configurations, finite-difference checks of
/// forces, Hessians, Newton's third law and the virial. Independent of the mesh/ generators.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace mesowall::dpd::test {

/// Regular triangular sheet of nx x ny particles, spacing a, in the z = 0 plane; row j is
/// shifted by a/2 when j is odd. Triangles are counter-clockwise seen from +z. Matrix edges are
/// the unique triangle edges. Groups x_min/x_max/y_min/y_max are the boundary columns/rows.
inline WallMesh make_lattice(int nx, int ny, double a, double h0) {
  WallMesh m;
  const int n = nx * ny;
  m.X0.setZero(3, n);
  const double dy = a * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.X0.col(j * nx + i) << i * a + (j % 2 ? 0.5 * a : 0.0), j * dy, 0.0;
  auto id = [nx](int i, int j) { return j * nx + i; };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      if (j % 2 == 0) { // row j unshifted, row j+1 shifted right
        m.topology.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.topology.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else { // row j shifted right
        m.topology.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        m.topology.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  std::map<std::pair<int, int>, int> seen;
  for (const auto& t : m.topology.triangles)
    for (int k = 0; k < 3; ++k) {
      int u = t[k], v = t[(k + 1) % 3];
      if (u > v)
        std::swap(u, v);
      if (seen.emplace(std::make_pair(u, v), 0).second)
        m.topology.matrix_edges.push_back({u, v});
    }
  m.kind.assign(n, ParticleKind::matrix);
  m.layer.assign(n, 0);
  m.h0 = Eigen::VectorXd::Constant(n, h0);
  m.triangle_h0 =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(m.topology.triangles.size()), h0);
  for (int j = 0; j < ny; ++j) {
    m.topology.groups["x_min"].push_back(id(0, j));
    m.topology.groups["x_max"].push_back(id(nx - 1, j));
  }
  for (int i = 0; i < nx; ++i) {
    m.topology.groups["y_min"].push_back(id(i, 0));
    m.topology.groups["y_max"].push_back(id(i, ny - 1));
  }
  return m;
}

/// Moves every reference position by a uniform random in-plane offset of at most amp * a
/// (keeps the mesh valid for amp < ~0.2); z stays 0 so the reference sheet stays flat.
inline void perturb_reference(WallMesh& m, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  for (Eigen::Index i = 0; i < m.X0.cols(); ++i) {
    m.X0(0, i) += u(rng);
    m.X0(1, i) += u(rng);
  }
}

/// Random per-particle and per-triangle reference thickness h0 * (1 +- spread).
inline void randomize_thickness(WallMesh& m, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - spread, 1.0 + spread);
  for (Eigen::Index i = 0; i < m.h0.size(); ++i)
    m.h0[i] *= u(rng);
  for (Eigen::Index i = 0; i < m.triangle_h0.size(); ++i)
    m.triangle_h0[i] *= u(rng);
}

/// Adds one fibre particle per matrix triangle of the lattice (at barycentric point bary of the
/// triangle, bound to it) and one family "f" of bonds joining the fibre particles of triangles
/// sharing an edge, d_f0 = 0.7 * rest length. Returns the first fibre particle index.
inline int add_fibre_overlay(WallMesh& m, const Eigen::Vector3d& bary) {
  const int n0 = static_cast<int>(m.X0.cols());
  const auto& tris = m.topology.triangles;
  const int nt = static_cast<int>(tris.size());
  Positions x(3, n0 + nt);
  x.leftCols(n0) = m.X0;
  for (int t = 0; t < nt; ++t) {
    x.col(n0 + t) = bary[0] * m.X0.col(tris[t][0]) + bary[1] * m.X0.col(tris[t][1]) +
                    bary[2] * m.X0.col(tris[t][2]);
    m.topology.bindings.push_back({n0 + t, t, bary});
  }
  m.X0 = x;
  Eigen::VectorXd h(n0 + nt);
  h.head(n0) = m.h0;
  for (int t = 0; t < nt; ++t)
    h[n0 + t] = m.triangle_h0[t];
  m.h0 = h;
  m.kind.resize(n0 + nt, ParticleKind::fibre);
  m.layer.resize(n0 + nt, 0);
  std::map<std::pair<int, int>, int> edge_triangle;
  FibreFamily fam;
  fam.name = "f";
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      int u = tris[t][k], v = tris[t][(k + 1) % 3];
      if (u > v)
        std::swap(u, v);
      auto [it, ins] = edge_triangle.emplace(std::make_pair(u, v), t);
      if (!ins) {
        fam.bonds.push_back({n0 + it->second, n0 + t});
        fam.d_f0.push_back(0.7 * (m.X0.col(n0 + it->second) - m.X0.col(n0 + t)).norm());
      }
    }
  m.topology.fibre_families.push_back(fam);
  return n0;
}

/// Regular octahedron (6 vertices, 8 outward faces) of circumradius r centred at the origin.
inline WallMesh make_octahedron(double r, double h0) {
  WallMesh m;
  m.X0.setZero(3, 6);
  m.X0.col(0) << r, 0, 0;
  m.X0.col(1) << -r, 0, 0;
  m.X0.col(2) << 0, r, 0;
  m.X0.col(3) << 0, -r, 0;
  m.X0.col(4) << 0, 0, r;
  m.X0.col(5) << 0, 0, -r;
  m.topology.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                          {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  m.kind.assign(6, ParticleKind::matrix);
  m.layer.assign(6, 0);
  m.h0 = Eigen::VectorXd::Constant(6, h0);
  m.triangle_h0 = Eigen::VectorXd::Constant(8, h0);
  return m;
}

/// Regular icosahedron of circumradius r (12 vertices, 20 outward faces).
inline WallMesh make_icosahedron(double r, double h0) {
  WallMesh m;
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  const double v[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                           {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                           {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  m.X0.setZero(3, 12);
  for (int i = 0; i < 12; ++i)
    m.X0.col(i) = Eigen::Vector3d(v[i][0], v[i][1], v[i][2]).normalized() * r;
  m.topology.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  m.kind.assign(12, ParticleKind::matrix);
  m.layer.assign(12, 0);
  m.h0 = Eigen::VectorXd::Constant(12, h0);
  m.triangle_h0 = Eigen::VectorXd::Constant(20, h0);
  return m;
}

/// Open prism tube about the z axis: n_theta vertices per ring at angles 2 pi k / n_theta, radius
/// r, n_z rings spaced dz, aligned rings, each quad split into two outward triangles.
inline WallMesh make_prism_tube(int n_theta, int n_z, double r, double dz, double h0) {
  WallMesh m;
  const int n = n_theta * n_z;
  m.X0.setZero(3, n);
  auto id = [n_theta](int k, int j) { return j * n_theta + ((k % n_theta) + n_theta) % n_theta; };
  for (int j = 0; j < n_z; ++j)
    for (int k = 0; k < n_theta; ++k) {
      const double th = 2.0 * M_PI * k / n_theta;
      m.X0.col(id(k, j)) << r * std::cos(th), r * std::sin(th), j * dz;
    }
  for (int j = 0; j + 1 < n_z; ++j)
    for (int k = 0; k < n_theta; ++k) {
      // outward normal: (theta direction) x (z direction) = radial
      m.topology.triangles.push_back({id(k, j), id(k + 1, j), id(k + 1, j + 1)});
      m.topology.triangles.push_back({id(k, j), id(k + 1, j + 1), id(k, j + 1)});
    }
  m.kind.assign(n, ParticleKind::matrix);
  m.layer.assign(n, 0);
  m.h0 = Eigen::VectorXd::Constant(n, h0);
  m.triangle_h0 =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(m.topology.triangles.size()), h0);
  for (int k = 0; k < n_theta; ++k) {
    m.topology.groups["z_min"].push_back(id(k, 0));
    m.topology.groups["z_max"].push_back(id(k, n_z - 1));
  }
  return m;
}

/// x + uniform random displacement in [-amp, amp]^3 per particle.
inline Positions perturbed(const Positions& x, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  Positions y = x;
  for (Eigen::Index i = 0; i < y.cols(); ++i)
    for (int c = 0; c < 3; ++c)
      y(c, i) += u(rng);
  return y;
}

/// Rotation matrix about unit axis by angle (Rodrigues).
inline Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// Forces of a term alone at x.
inline Positions forces(const ForceTerm& term, const Positions& x) {
  Positions f = Positions::Zero(3, x.cols());
  term.add_forces(x, f);
  return f;
}

/// max |f + grad_FD U| / max |f| with central differences of step h.
inline double force_gradient_error(const ForceTerm& term, const Positions& x, double h) {
  const Positions f = forces(term, x);
  Positions y = x;
  double err = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x0 = y(c, i);
      y(c, i) = x0 + h;
      const double ep = term.energy(y);
      y(c, i) = x0 - h;
      const double em = term.energy(y);
      y(c, i) = x0;
      err = std::max(err, std::abs(f(c, i) + (ep - em) / (2.0 * h)));
    }
  const double scale = f.cwiseAbs().maxCoeff();
  return scale > 0.0 ? err / scale : err;
}

/// Dense Hessian from the term's triplets.
inline Eigen::MatrixXd dense_hessian(const ForceTerm& term, const Positions& x) {
  Triplets t;
  term.add_hessian(x, t);
  const Eigen::Index n = 3 * x.cols();
  Eigen::SparseMatrix<double> s(n, n);
  s.setFromTriplets(t.begin(), t.end());
  return Eigen::MatrixXd(s);
}

/// max |H + d f / d x (FD)| / max |H|, and the asymmetry of H relative to max |H|.
inline double hessian_error(const ForceTerm& term, const Positions& x, double h,
                            double* asymmetry = nullptr) {
  const Eigen::MatrixXd hh = dense_hessian(term, x);
  const Eigen::Index n = 3 * x.cols();
  Eigen::MatrixXd fd(n, n);
  Positions y = x;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index i = j / 3;
    const int c = static_cast<int>(j % 3);
    const double x0 = y(c, i);
    y(c, i) = x0 + h;
    const Positions fp = forces(term, y);
    y(c, i) = x0 - h;
    const Positions fm = forces(term, y);
    y(c, i) = x0;
    const Positions d = (fm - fp) / (2.0 * h);
    fd.col(j) = Eigen::Map<const Eigen::VectorXd>(d.data(), n);
  }
  const double scale = std::max(hh.cwiseAbs().maxCoeff(), 1e-300);
  if (asymmetry)
    *asymmetry = (hh - hh.transpose()).cwiseAbs().maxCoeff() / scale;
  return (hh - fd).cwiseAbs().maxCoeff() / scale;
}

/// |sum f| and |sum x x f| relative to sum |f| and sum |x||f|.
inline void net_force_torque(const ForceTerm& term, const Positions& x, double& force_rel,
                             double& torque_rel) {
  const Positions f = forces(term, x);
  Eigen::Vector3d ft = Eigen::Vector3d::Zero(), tq = Eigen::Vector3d::Zero();
  double fs = 0.0, ts = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    ft += f.col(i);
    tq += x.col(i).cross(f.col(i));
    fs += f.col(i).norm();
    ts += x.col(i).norm() * f.col(i).norm();
  }
  force_rel = ft.norm() / std::max(fs, 1e-300);
  torque_rel = tq.norm() / std::max(ts, 1e-300);
}

/// Relative difference between add_virial() with unit weights and sum_i x_i (x) f_i.
inline double virial_error(const ForceTerm& term, const Positions& x) {
  const Positions f = forces(term, x);
  Eigen::Matrix3d ref = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    ref += x.col(i) * f.col(i).transpose();
  Eigen::Matrix3d v = Eigen::Matrix3d::Zero();
  term.add_virial(x, Eigen::VectorXd::Ones(x.cols()), v);
  return (v - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
}

/// Unit weights on the reference particles of the interior window of a flat lattice whose
/// reference lies in x, y >= 0: 0.3 max < x < 0.7 max and the same in y (0 elsewhere); n_window
/// receives their number. For virial (Cauchy-Born) stresses away from the free edges.
inline Eigen::VectorXd interior_window(const WallMesh& m, int& n_window) {
  const double xmax = m.X0.row(0).maxCoeff(), ymax = m.X0.row(1).maxCoeff();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m.X0.cols());
  n_window = 0;
  for (Eigen::Index i = 0; i < m.X0.cols(); ++i)
    if (m.X0(0, i) > 0.3 * xmax && m.X0(0, i) < 0.7 * xmax && m.X0(1, i) > 0.3 * ymax &&
        m.X0(1, i) < 0.7 * ymax) {
      w[i] = 1.0;
      ++n_window;
    }
  return w;
}

/// Largest eigenvalue of each particle's 3x3 diagonal Hessian block (for stiffness bounds).
inline double max_diagonal_block_eigenvalue(const Eigen::MatrixXd& h) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < h.rows() / 3; ++i) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(h.block<3, 3>(3 * i, 3 * i));
    m = std::max(m, es.eigenvalues().cwiseAbs().maxCoeff());
  }
  return m;
}

/// Finite-difference steps and tolerances of expect_consistent_term() (relative measures of
/// force_gradient_error, hessian_error, net_force_torque and virial_error above).
struct TermChecks {
  double force_step = 1e-6;   ///< FD step of the energy gradient
  double hessian_step = 1e-6; ///< FD step of the force Jacobian
  double force = 1e-6;        ///< f against -grad U
  double hessian = 1e-6;      ///< H against -d f / d x
  double asymmetry = 1e-12;   ///< H - H^T
  double net_force = 1e-13;   ///< |sum f|
  double net_torque = 1e-13;  ///< |sum x x f|
  double virial = 1e-12;      ///< add_virial against sum x (x) f
  double bound_slack = 0.0;   ///< stiffness_bound (1 + slack) >= largest diagonal-block eigenvalue
};

/// The consistency checks of a conservative term with a Hessian at x: force = -grad U (FD),
/// Hessian = -d f / d x (FD) and symmetric, Newton's third law (zero net force and torque), the
/// virial (for terms that have one), and the stiffness bound above every particle's diagonal
/// Hessian block. `what` labels a failure.
inline void expect_consistent_term(const ForceTerm& term, const Positions& x, const TermChecks& c,
                                   const std::string& what = {}) {
  EXPECT_LT(force_gradient_error(term, x, c.force_step), c.force) << what;
  double asym = 1.0;
  EXPECT_LT(hessian_error(term, x, c.hessian_step, &asym), c.hessian) << what;
  EXPECT_LT(asym, c.asymmetry) << what;
  double fr, tr;
  net_force_torque(term, x, fr, tr);
  EXPECT_LT(fr, c.net_force) << what;
  EXPECT_LT(tr, c.net_torque) << what;
  if (term.has_virial())
    EXPECT_LT(virial_error(term, x), c.virial) << what;
  EXPECT_GE(term.stiffness_bound(x) * (1.0 + c.bound_slack),
            max_diagonal_block_eigenvalue(dense_hessian(term, x)))
      << what;
}

/// expect_consistent_term() for a term on the matrix surface (constructed as Term(mesh, D)), on
/// randomly perturbed configurations of an irregular flat lattice and of a prism tube.
template <class Term>
void expect_consistent_surface_term(double D) {
  TermChecks c;
  c.force_step = 1e-5;
  WallMesh m = make_lattice(6, 5, 1.0, 0.43);
  perturb_reference(m, 0.15, 3);
  const Term lattice(m, D);
  for (unsigned seed : {1u, 2u, 3u})
    expect_consistent_term(lattice, perturbed(1.2 * m.X0, 0.2, seed), c,
                           "lattice seed " + std::to_string(seed));
  const WallMesh t = make_prism_tube(7, 5, 1.5, 0.9, 0.43);
  const Term tube(t, D);
  for (unsigned seed : {4u, 5u, 21u})
    expect_consistent_term(tube, perturbed(t.X0, 0.25, seed), c,
                           "tube seed " + std::to_string(seed));
}

} // namespace mesowall::dpd::test
