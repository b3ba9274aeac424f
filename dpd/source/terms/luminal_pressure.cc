#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

LuminalPressure::LuminalPressure(const WallMesh& mesh, double pressure_kPa)
    : p_(pressure_kPa) {
  const auto& tris = mesh.topology.triangles;
  if (mesh.triangle_h0.size() != static_cast<Eigen::Index>(tris.size()))
    throw std::runtime_error("LuminalPressure: triangle_h0 size does not match the triangles");
  const Eigen::Index n = mesh.X0.cols();
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    for (int a = 0; a < 3; ++a)
      if (v[a] < 0 || v[a] >= n)
        throw std::runtime_error("LuminalPressure: triangle " + std::to_string(t) +
                                 " has an invalid particle index");
    tri_.push_back(v);
    const double a0 =
        0.5 *
        (mesh.X0.col(v[1]) - mesh.X0.col(v[0])).cross(mesh.X0.col(v[2]) - mesh.X0.col(v[0])).norm();
    h0a0_.push_back(mesh.triangle_h0[static_cast<Eigen::Index>(t)] * a0);
  }
  ratio_.assign(tri_.size(), 1.0);
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t t = 0; t < tri_.size(); ++t)
    for (int a = 0; a < 3; ++a)
      pairs.emplace_back(tri_[t][a], static_cast<int>(t));
  pull_ = terms::PullIndex(pairs, static_cast<int>(n));
  face_.assign(3 * tri_.size(), 0.0);
  freeze(mesh.X0);
}

void LuminalPressure::freeze(const Positions& xm) {
  // ratio_t = (r_t - h_t/2)/r_t = 1 - h0A0 / (2 A_t r_t) = 1 - h0A0 / (|n| r_t); raw arrays, no
  // hypot (slow): r_t = sqrt(cx^2 + cy^2) of the centroid.
  const double* x = xm.data();
  const std::size_t n_t = tri_.size();
  for (std::size_t t = 0; t < n_t; ++t) {
    const int i0 = 3 * tri_[t][0], i1 = 3 * tri_[t][1], i2 = 3 * tri_[t][2];
    const double cx = (x[i0] + x[i1] + x[i2]) * (1.0 / 3.0);
    const double cy = (x[i0 + 1] + x[i1 + 1] + x[i2 + 1]) * (1.0 / 3.0);
    const double r = std::sqrt(cx * cx + cy * cy);
    const double ax = x[i1] - x[i0], ay = x[i1 + 1] - x[i0 + 1], az = x[i1 + 2] - x[i0 + 2];
    const double bx = x[i2] - x[i0], by = x[i2 + 1] - x[i0 + 1], bz = x[i2 + 2] - x[i0 + 2];
    const double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    const double two_a = std::sqrt(nx * nx + ny * ny + nz * nz);
    const double h = two_a > 0.0 ? 2.0 * h0a0_[t] / two_a : 0.0;
    ratio_[t] = r > 0.0 ? (r - 0.5 * h) / r : 1.0;
  }
}

void LuminalPressure::update_coefficients(const Particles& particles) {
  freeze(particles.x);
}

namespace {

/// update_coefficients_with's loops on raw arrays: squared centroid radii first, then the factors
/// (r - h/2)/r on contiguous arrays (the square root and division vectorize).
MESOWALL_SIMD_BODY
void pressure_ratios_body(std::size_t n_t, const std::array<int, 3>* tri, const double* x,
                          const double* ht, double* ratio) {
  for (std::size_t t = 0; t < n_t; ++t) {
    const int i0 = 3 * tri[t][0], i1 = 3 * tri[t][1], i2 = 3 * tri[t][2];
    const double cx = (x[i0] + x[i1] + x[i2]) * (1.0 / 3.0);
    const double cy = (x[i0 + 1] + x[i1 + 1] + x[i2 + 1]) * (1.0 / 3.0);
    ratio[t] = cx * cx + cy * cy;
  }
  for (std::size_t t = 0; t < n_t; ++t) {
    const double r = std::sqrt(ratio[t]);
    const double h = std::isfinite(ht[t]) ? ht[t] : 0.0;
    const double q = (r - 0.5 * h) / r;
    ratio[t] = r > 0.0 ? q : 1.0;
  }
}

MESOWALL_SIMD_KERNEL(pressure_ratios, pressure_ratios_body,
                     (std::size_t n_t, const std::array<int, 3>* tri, const double* x,
                      const double* ht, double* ratio),
                     (n_t, tri, x, ht, ratio))

} // namespace

void LuminalPressure::update_coefficients_with(const Particles& particles,
                                               const Eigen::VectorXd& triangle_thickness) {
  const std::size_t n_t = tri_.size();
  terms::check_triangle_thickness_count("LuminalPressure::update_coefficients_with",
                                        triangle_thickness.size(), n_t);
  // as freeze(): h_t = h0A0 / A_t is the thickness pass's value to the bit (2 h0A0 / |n| there)
  pressure_ratios(n_t, tri_.data(), particles.x.data(), triangle_thickness.data(), ratio_.data());
}

double LuminalPressure::energy(const Positions& x) const {
  double e = 0.0;
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    e -= p_ * ratio_[t] * x.col(v[0]).dot(x.col(v[1]).cross(x.col(v[2]))) / 6.0;
  }
  return e;
}

void LuminalPressure::add_forces(const Positions& xm, Positions& fm) const {
  // Face forces (P_eff/6) n_t of every triangle on a contiguous array, then each vertex sums its
  // triangles' in ascending t (terms::PullIndex: bitwise the triangle-by-triangle scatter).
  const double* x = xm.data();
  double* g = face_.data();
  const std::size_t n_t = tri_.size();
  const double p6 = p_ / 6.0;
  for (std::size_t t = 0; t < n_t; ++t, g += 3) {
    const int i0 = 3 * tri_[t][0], i1 = 3 * tri_[t][1], i2 = 3 * tri_[t][2];
    const double ax = x[i1] - x[i0], ay = x[i1 + 1] - x[i0 + 1], az = x[i1 + 2] - x[i0 + 2];
    const double bx = x[i2] - x[i0], by = x[i2 + 1] - x[i0 + 1], bz = x[i2 + 2] - x[i0 + 2];
    const double c = p6 * ratio_[t];
    g[0] = c * (ay * bz - az * by);
    g[1] = c * (az * bx - ax * bz);
    g[2] = c * (ax * by - ay * bx);
  }
  pull_.pull(face_.data(), fm.data());
}

double LuminalPressure::stiffness_bound(const Positions& x) const {
  // |d f_i / d x_j| = |P_eff|/6 |x_{j+2} - x_{j+1}|: sum over incident triangles of the
  // diagonal-block norm of the symmetrised stiffness is zero, so bound the off-diagonal coupling.
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const double pe = std::abs(p_ * ratio_[t]) / 6.0;
    for (int k = 0; k < 3; ++k)
      scratch_[static_cast<std::size_t>(v[k])] +=
          pe * ((x.col(v[(k + 1) % 3]) - x.col(v[k])).norm() +
                (x.col(v[(k + 2) % 3]) - x.col(v[k])).norm());
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

void LuminalPressure::add_hessian(const Positions& x, Triplets& hessian) const {
  // f_i = (P_eff/6) n for i in t, d n / d x_j = J_j = [x_{j+2} - x_{j+1}]_x.
  // K = -(df/dx + df/dx^T)/2, block (i, j) = (P_eff/12)(J_i - J_j) (J skew).
  hessian.reserve(hessian.size() + 54 * tri_.size());
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const double c = p_ * ratio_[t] / 12.0;
    Eigen::Matrix3d j[3];
    for (int k = 0; k < 3; ++k)
      j[k] = terms::cross_matrix(x.col(v[(k + 2) % 3]) - x.col(v[(k + 1) % 3]));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b)
          terms::push_block(hessian, v[a], v[b], c * (j[a] - j[b]));
  }
}

/// Full (non-symmetric) load stiffness K = -df/dx of the face forces f_i = P g_t/6 N_t on each
/// vertex of a triangle, N_t = (x2 - x1) x (x3 - x1): df/dx1 = P g/6 [x3 - x2]x,
/// df/dx2 = -P g/6 [x3 - x1]x, df/dx3 = P g/6 [x2 - x1]x, plus the derivative of the thin-wall
/// factor g_t = (r_t - h_t/2)/r_t = 1 - q_t, q_t = h0A0/(2 A_t r_t) (h_t = h0 A0/A_t, r_t the
/// centroid distance from the axis), which the term freezes within a force evaluation:
/// grad_b g = q (grad_b A / A + grad_b r / r), grad_b A = (x_{b+1} - x_{b+2}) x n / 2,
/// grad_b r = (c_x, c_y, 0) / (3 r). Without it Newton converges only linearly (rate ~0.5 on the
/// carotid tube, where h/(2 r) reaches 0.16). q_t is recovered from the frozen ratio at x.
void LuminalPressure::add_full_tangent(const Positions& x, Triplets& t) const {
  using terms::cross_matrix;
  for (std::size_t k = 0; k < tri_.size(); ++k) {
    const auto& v = tri_[k];
    const double c = p_ * ratio_[k] / 6.0;
    if (p_ == 0.0)
      continue;
    const Vector3d x1 = x.col(v[0]), x2 = x.col(v[1]), x3 = x.col(v[2]);
    const Eigen::Matrix3d d[3] = {c * cross_matrix(x3 - x2), -c * cross_matrix(x3 - x1),
                                  c * cross_matrix(x2 - x1)};
    // Derivative of the frozen factor.
    const Vector3d N = (x2 - x1).cross(x3 - x1);
    const double two_a = N.norm();
    const Vector3d cen = (x1 + x2 + x3) / 3.0;
    const double r = std::hypot(cen.x(), cen.y());
    const double q = 1.0 - ratio_[k];
    Vector3d grad_g[3];
    const bool with_g = q != 0.0 && two_a > 0.0 && r > 0.0;
    if (with_g) {
      const Vector3d n = N / two_a;
      const double area = 0.5 * two_a;
      const Vector3d grad_r(cen.x() / (3.0 * r), cen.y() / (3.0 * r), 0.0);
      const Vector3d xs[3] = {x1, x2, x3};
      for (int b = 0; b < 3; ++b) {
        const Vector3d grad_a = 0.5 * (xs[(b + 1) % 3] - xs[(b + 2) % 3]).cross(n);
        grad_g[b] = q * (grad_a / area + grad_r / r);
      }
    }
    const double p6 = p_ / 6.0;
    for (int a = 0; a < 3; ++a)     // force on vertex a (the same for all three)
      for (int b = 0; b < 3; ++b) { // derivative with respect to vertex b
        Eigen::Matrix3d kblk = -d[b];
        if (with_g)
          kblk -= p6 * N * grad_g[b].transpose();
        terms::push_block(t, v[a], v[b], kblk);
      }
  }
}

} // namespace mesowall::dpd
