#pragma once
/// @file term_geometry.h
/// @brief Small inline kernels shared by the force terms: triangle area, its gradient and its
/// analytic Hessian, pair-spring Hessian blocks, triplet helpers. No allocation, no virtual calls.

#include <mesowall/dpd/force_term.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::dpd::terms {

/// Skew matrix [v]_x with [v]_x a = v x a.
inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// Area of triangle (x0, x1, x2) and its gradient g[i] = dA/dx_i = (1/2) n_hat x (x_{i+2} -
/// x_{i+1}). Returns the area; n (unnormalised, |n| = 2A) is written if non-null.
inline double triangle_area_gradient(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                                     const Eigen::Vector3d& x2, Eigen::Vector3d g[3],
                                     Eigen::Vector3d* n_out = nullptr) {
  const Eigen::Vector3d n = (x1 - x0).cross(x2 - x0);
  const double two_a = n.norm();
  const Eigen::Vector3d nh = two_a > 0.0 ? Eigen::Vector3d(n / two_a) : Eigen::Vector3d::Zero();
  g[0] = 0.5 * nh.cross(x2 - x1);
  g[1] = 0.5 * nh.cross(x0 - x2);
  g[2] = 0.5 * nh.cross(x1 - x0);
  if (n_out)
    *n_out = n;
  return 0.5 * two_a;
}

/// Analytic Hessian of the triangle area, 9 x 9 (block (i, j) = d^2 A / dx_i dx_j):
/// \f$ \partial^2 A/\partial x_i \partial x_j = \frac{1}{2|n|} J_i^T (I - \hat n \hat n^T) J_j
///     + \frac12 S_{ij} \f$ with \f$ J_i = [x_{i+2} - x_{i+1}]_\times = \partial n/\partial x_i
///     \f$,
/// \f$ S_{i,i+1} = -[\hat n]_\times \f$, \f$ S_{i+1,i} = [\hat n]_\times \f$, \f$ S_{ii} = 0 \f$.
inline void triangle_area_hessian(const Eigen::Vector3d x[3], Eigen::Matrix<double, 9, 9>& h) {
  const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]);
  const double nn = n.norm();
  h.setZero();
  if (nn <= 0.0)
    return;
  const Eigen::Vector3d nh = n / nn;
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - nh * nh.transpose();
  Eigen::Matrix3d j[3];
  for (int i = 0; i < 3; ++i)
    j[i] = cross_matrix(x[(i + 2) % 3] - x[(i + 1) % 3]);
  const Eigen::Matrix3d s = cross_matrix(nh);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      Eigen::Matrix3d blk = (0.5 / nn) * j[a].transpose() * p * j[b];
      if (b == (a + 1) % 3)
        blk -= 0.5 * s;
      else if (a == (b + 1) % 3)
        blk += 0.5 * s;
      h.block<3, 3>(3 * a, 3 * b) = blk;
    }
}

/// Appends a dense 3x3 block at particle pair (i, j).
inline void push_block(Triplets& t, int i, int j, const Eigen::Matrix3d& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      t.emplace_back(3 * i + r, 3 * j + c, b(r, c));
}

/// Pair-potential Hessian K = phi'' n n^T + (phi'/l)(I - n n^T) added as
/// [[K, -K], [-K, K]] on particles (i, j).
inline void push_pair_hessian(Triplets& t, int i, int j, const Eigen::Vector3d& n, double d2,
                              double d1_over_l) {
  const Eigen::Matrix3d nn = n * n.transpose();
  const Eigen::Matrix3d k = d2 * nn + d1_over_l * (Eigen::Matrix3d::Identity() - nn);
  push_block(t, i, i, k);
  push_block(t, j, j, k);
  push_block(t, i, j, -k);
  push_block(t, j, i, -k);
}

/// Appends a 9 x 9 element matrix on the three particles of a triangle.
inline void push_triangle_matrix(Triplets& t, const int v[3],
                                 const Eigen::Matrix<double, 9, 9>& m) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      push_block(t, v[a], v[b], m.block<3, 3>(3 * a, 3 * b));
}

/// Gather ("pull") form of a term's force scatter. A term whose loop adds contribution vectors
/// g_s (3 doubles each, slot s) into f[p] in some order writes them to a contiguous array instead
/// and calls pull(); pull() adds to every particle, in registers, its contributions in the
/// order the scatter loop added them, and stores it once. The same additions in the same order:
/// the forces are bitwise those of the scatter loop (a subtraction f -= v is stored as g = -v:
/// a - v == a + (-v) in IEEE arithmetic). It removes the scattered read-modify-write of f (and
/// the store-to-load chains through particles shared by consecutive triangles or bonds).
class PullIndex {
 public:
  PullIndex() = default;
  /// `pairs` = (particle, slot) in the order the scatter loop adds slot's vector into particle's
  /// force; every particle index in [0, n_particles).
  PullIndex(const std::vector<std::pair<int, int>>& pairs, int n_particles) {
    std::vector<int> count(static_cast<std::size_t>(n_particles), 0);
    for (const auto& ps : pairs)
      ++count[static_cast<std::size_t>(ps.first)];
    std::vector<int> pos(static_cast<std::size_t>(n_particles), -1);
    start_.push_back(0);
    for (int p = 0; p < n_particles; ++p) {
      const int c = count[static_cast<std::size_t>(p)];
      if (c == 0)
        continue;
      pos[static_cast<std::size_t>(p)] = start_.back();
      particle3_.push_back(3 * p);
      start_.push_back(start_.back() + c);
    }
    slot3_.resize(pairs.size());
    for (const auto& ps : pairs) // stable: each particle's slots in the given order
      slot3_[static_cast<std::size_t>(pos[static_cast<std::size_t>(ps.first)]++)] = 3 * ps.second;
  }

  /// f[p] += g[s] over the (p, s) pairs, per particle in the given order; g has 3 doubles per slot.
  void pull(const double* g, double* f) const {
    const std::size_t n = particle3_.size();
    const int* slot = slot3_.data();
    for (std::size_t q = 0; q < n; ++q) {
      const int p = particle3_[q], e = start_[q + 1];
      double sx = f[p], sy = f[p + 1], sz = f[p + 2];
      for (int r = start_[q]; r < e; ++r) {
        const double* gs = g + slot[r];
        sx += gs[0];
        sy += gs[1];
        sz += gs[2];
      }
      f[p] = sx;
      f[p + 1] = sy;
      f[p + 2] = sz;
    }
  }

 private:
  std::vector<int> particle3_; ///< 3 x particle index of every particle with a contribution
  std::vector<int> start_;     ///< CSR offsets into slot3_
  std::vector<int> slot3_;     ///< 3 x slot, per particle in the scatter loop's order
};

/// Checks that ForceTerm::update_coefficients_with() got one thickness per triangle of the term
/// (`who`: the calling function, for the message).
inline void check_triangle_thickness_count(const char* who, Eigen::Index n_given,
                                           std::size_t n_triangles) {
  if (static_cast<std::size_t>(n_given) != n_triangles)
    throw std::runtime_error(std::string(who) + ": " + std::to_string(n_given) +
                             " triangle thicknesses for " + std::to_string(n_triangles) +
                             " triangles (the term must be built on the scene's mesh)");
}

} // namespace mesowall::dpd::terms
