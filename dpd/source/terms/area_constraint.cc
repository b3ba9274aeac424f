#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/term_geometry.h>
#include <mesowall/dpd/threads.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

AreaConstraint::AreaConstraint(const WallMesh& mesh, double k_a)
    : k_a_(k_a) {
  const auto& tris = mesh.topology.triangles;
  if (mesh.triangle_h0.size() != static_cast<Eigen::Index>(tris.size()))
    throw std::runtime_error("AreaConstraint: triangle_h0 size does not match the triangles");
  const Eigen::Index n = mesh.X0.cols();
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    for (int a = 0; a < 3; ++a)
      if (v[a] < 0 || v[a] >= n)
        throw std::runtime_error("AreaConstraint: triangle " + std::to_string(t) +
                                 " has an invalid particle index");
    const double a0 =
        0.5 *
        (mesh.X0.col(v[1]) - mesh.X0.col(v[0])).cross(mesh.X0.col(v[2]) - mesh.X0.col(v[0])).norm();
    if (!(a0 > 0.0))
      throw std::runtime_error("AreaConstraint: triangle " + std::to_string(t) +
                               " has zero reference area");
    tri_.push_back(v);
    a0_.push_back(a0);
    h0_.push_back(mesh.triangle_h0[static_cast<Eigen::Index>(t)]);
  }
  h_ = h0_;
  h0a0_.resize(tri_.size());
  c_.resize(tri_.size());
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    h0a0_[t] = h0_[t] * a0_[t];
    c_[t] = k_a_ * h_[t] / a0_[t];
  }
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

void AreaConstraint::update_coefficients(const Particles& particles) {
  const double* x = particles.x.data();
  const std::size_t n_t = tri_.size();
  for (std::size_t t = 0; t < n_t; ++t) {
    const int i0 = 3 * tri_[t][0], i1 = 3 * tri_[t][1], i2 = 3 * tri_[t][2];
    const double ax = x[i1] - x[i0], ay = x[i1 + 1] - x[i0 + 1], az = x[i1 + 2] - x[i0 + 2];
    const double bx = x[i2] - x[i0], by = x[i2 + 1] - x[i0 + 1], bz = x[i2 + 2] - x[i0 + 2];
    const double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    const double a = 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
    h_[t] = a > 0.0 ? h0a0_[t] / a : h0_[t];
    c_[t] = k_a_ * h_[t] / a0_[t];
  }
}

namespace {

/// update_coefficients_with's loop on raw arrays (the select and the division vectorize).
MESOWALL_SIMD_BODY
void area_coefficients_body(std::size_t n_t, double k_a, const double* ht, const double* h0,
                            const double* a0, double* h, double* c) {
  for (std::size_t t = 0; t < n_t; ++t) {
    const double ht_t = std::isfinite(ht[t]) ? ht[t] : h0[t];
    h[t] = ht_t;
    c[t] = k_a * ht_t / a0[t];
  }
}

MESOWALL_SIMD_KERNEL(area_coefficients, area_coefficients_body,
                     (std::size_t n_t, double k_a, const double* ht, const double* h0,
                      const double* a0, double* h, double* c),
                     (n_t, k_a, ht, h0, a0, h, c))

} // namespace

void AreaConstraint::update_coefficients_with(const Particles& particles,
                                              const Eigen::VectorXd& triangle_thickness) {
  const std::size_t n_t = tri_.size();
  terms::check_triangle_thickness_count("AreaConstraint::update_coefficients_with",
                                        triangle_thickness.size(), n_t);
  // ht = h0A0 / A exactly as in update_coefficients(); A = 0 (or NaN) gives a non-finite ht
  parallel_chunks(n_t, refresh_chunk, [&](std::size_t t0, std::size_t t1) {
    area_coefficients(t1 - t0, k_a_, triangle_thickness.data() + t0, h0_.data() + t0,
                      a0_.data() + t0, h_.data() + t0, c_.data() + t0);
  });
}

double AreaConstraint::energy(const Positions& x) const {
  return energy_range(x, 0, tri_.size());
}

double AreaConstraint::energy_range(const Positions& x, std::size_t t0, std::size_t t1) const {
  double e = 0.0;
  for (std::size_t t = t0; t < t1; ++t) {
    const auto& v = tri_[t];
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    const double da = a - a0_[t];
    e += 0.5 * k_a_ * h_[t] * da * da / a0_[t];
  }
  return e;
}

namespace {

/// The add_forces loop (see AreaConstraint::add_forces) on raw arrays.
MESOWALL_SIMD_BODY
void area_forces_body(std::size_t n_t, const std::array<int, 3>* tr, const double* c,
                      const double* a0, const double* x, double* f) {
  constexpr std::size_t block = 128;
  alignas(64) double bnx[block], bny[block], bnz[block], bk[block];
  for (std::size_t t0 = 0; t0 < n_t; t0 += block) {
    const std::size_t nb = std::min(block, n_t - t0);
    const std::array<int, 3>* tb = tr + t0;
    for (std::size_t k = 0; k < nb; ++k) {
      const int i0 = 3 * tb[k][0], i1 = 3 * tb[k][1], i2 = 3 * tb[k][2];
      const double ax = x[i1] - x[i0], ay = x[i1 + 1] - x[i0 + 1], az = x[i1 + 2] - x[i0 + 2];
      const double bx = x[i2] - x[i0], by = x[i2 + 1] - x[i0 + 1], bz = x[i2 + 2] - x[i0 + 2];
      bnx[k] = ay * bz - az * by;
      bny[k] = az * bx - ax * bz;
      bnz[k] = ax * by - ay * bx;
    }
    const double *cb = c + t0, *a0b = a0 + t0;
    for (std::size_t k = 0; k < nb; ++k) {
      const double nn = std::sqrt(bnx[k] * bnx[k] + bny[k] * bny[k] + bnz[k] * bnz[k]);
      bk[k] = -cb[k] * (0.25 - 0.5 * a0b[k] / nn);
    }
    for (std::size_t k = 0; k < nb; ++k) {
      const int i0 = 3 * tb[k][0], i1 = 3 * tb[k][1], i2 = 3 * tb[k][2];
      const double p0x = x[i0], p0y = x[i0 + 1], p0z = x[i0 + 2];
      const double p1x = x[i1], p1y = x[i1 + 1], p1z = x[i1 + 2];
      const double p2x = x[i2], p2y = x[i2 + 1], p2z = x[i2 + 2];
      const double ax = p1x - p0x, ay = p1y - p0y, az = p1z - p0z;
      const double bx = p2x - p0x, by = p2y - p0y, bz = p2z - p0z;
      const double nx = bnx[k], ny = bny[k], nz = bnz[k], kk = bk[k];
      // e_0 = p2 - p1, e_1 = p0 - p2 = -b, e_2 = p1 - p0 = a
      const double ex = p2x - p1x, ey = p2y - p1y, ez = p2z - p1z;
      f[i0] += kk * (ny * ez - nz * ey);
      f[i0 + 1] += kk * (nz * ex - nx * ez);
      f[i0 + 2] += kk * (nx * ey - ny * ex);
      f[i1] -= kk * (ny * bz - nz * by);
      f[i1 + 1] -= kk * (nz * bx - nx * bz);
      f[i1 + 2] -= kk * (nx * by - ny * bx);
      f[i2] += kk * (ny * az - nz * ay);
      f[i2 + 1] += kk * (nz * ax - nx * az);
      f[i2 + 2] += kk * (nx * ay - ny * ax);
    }
  }
}

MESOWALL_SIMD_KERNEL(area_forces, area_forces_body,
                     (std::size_t n_t, const std::array<int, 3>* tr, const double* c,
                      const double* a0, const double* x, double* f),
                     (n_t, tr, c, a0, x, f))

} // namespace

void AreaConstraint::add_forces(const Positions& xm, Positions& fm) const {
  // f_k = -dU/dA (n x e_k)/(2|n|), dU/dA = k_a h_t (A - A0)/A0 = c_t (A - A0), A = |n|/2:
  // f_k = -c_t (1/4 - A0/(2|n|)) (n x e_k). In blocks of `block` triangles: (1) the normals;
  // (2) the factors on contiguous arrays (the square root and the division vectorize: their
  // latency per triangle dominated the one-pass loop); (3) the scatter, with the edge vectors
  // recomputed from the positions. The same operations in the same order as one pass: the forces
  // are bitwise those of the one-pass loop.
  forces_range(xm, fm, 0, tri_.size());
}

void AreaConstraint::forces_range(const Positions& x, Positions& f, std::size_t t0,
                                  std::size_t t1) const {
  area_forces(t1 - t0, tri_.data() + t0, c_.data() + t0, a0_.data() + t0, x.data(), f.data());
}

bool AreaConstraint::partition(const BlockPartition& p) {
  groups_.build(p, tri_);
  return true;
}

double AreaConstraint::energy_group(const Positions& x, std::size_t g) const {
  double e = 0.0;
  for (const auto& r : groups_.runs(g))
    e += energy_range(x, r[0], r[1]);
  return e;
}

void AreaConstraint::add_forces_group(const Positions& x, Positions& f, std::size_t g) const {
  for (const auto& r : groups_.runs(g))
    forces_range(x, f, r[0], r[1]);
}

void AreaConstraint::add_hessian_group(const Positions& x, Triplets& hessian,
                                       std::size_t g) const {
  hessian.reserve(hessian.size() + 81 * groups_.size(g));
  for (const auto& r : groups_.runs(g))
    hessian_range(x, hessian, r[0], r[1]);
}

double AreaConstraint::stiffness_bound(const Positions& x) const {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    const double d2 = std::abs(k_a_ * h_[t] / a0_[t]);
    const double d1 = std::abs(k_a_ * h_[t] * (a - a0_[t]) / a0_[t]);
    for (int k = 0; k < 3; ++k) {
      const double e2 = (p[(k + 2) % 3] - p[(k + 1) % 3]).squaredNorm();
      scratch_[static_cast<std::size_t>(v[k])] += 0.25 * e2 * (d2 + (a > 0.0 ? d1 / a : 0.0));
    }
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

void AreaConstraint::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 81 * tri_.size());
  hessian_range(x, hessian, 0, tri_.size());
}

void AreaConstraint::hessian_range(const Positions& x, Triplets& hessian, std::size_t t0,
                                   std::size_t t1) const {
  Eigen::Matrix<double, 9, 9> ha;
  Eigen::Matrix<double, 9, 1> ga;
  Vector3d g[3];
  for (std::size_t t = t0; t < t1; ++t) {
    const int v[3] = {tri_[t][0], tri_[t][1], tri_[t][2]};
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = terms::triangle_area_gradient(p[0], p[1], p[2], g);
    terms::triangle_area_hessian(p, ha);
    for (int k = 0; k < 3; ++k)
      ga.segment<3>(3 * k) = g[k];
    const double d2 = k_a_ * h_[t] / a0_[t];
    const double d1 = d2 * (a - a0_[t]);
    const Eigen::Matrix<double, 9, 9> m = d2 * ga * ga.transpose() + d1 * ha;
    terms::push_triangle_matrix(hessian, v, m);
  }
}

void AreaConstraint::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                                Eigen::Matrix3d& virial) const {
  Vector3d g[3];
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = terms::triangle_area_gradient(p[0], p[1], p[2], g);
    const double w = (weight[v[0]] + weight[v[1]] + weight[v[2]]) / 3.0;
    const double dua = k_a_ * h_[t] * (a - a0_[t]) / a0_[t];
    const Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    for (int k = 0; k < 3; ++k)
      virial -= (w * dua) * (p[k] - c) * g[k].transpose();
  }
}

void AreaConstraint::for_each_element_virial(const Positions& x,
                                             const ElementVirialSink& sink) const {
  Vector3d g[3];
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = terms::triangle_area_gradient(p[0], p[1], p[2], g);
    const double dua = k_a_ * h_[t] * (a - a0_[t]) / a0_[t];
    const Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k)
      w -= dua * (p[k] - c) * g[k].transpose();
    sink(v.data(), 3, w);
  }
}

std::optional<std::string> AreaConstraint::check(const Positions& x) const {
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    if (!(a > 1e-12 * a0_[t]) || !std::isfinite(a)) {
      std::ostringstream s;
      s << "area_constraint: triangle " << t << " (particles " << v[0] << ", " << v[1] << ", "
        << v[2] << ") collapsed or non-finite: area " << a << " of reference " << a0_[t];
      return s.str();
    }
  }
  return std::nullopt;
}

} // namespace mesowall::dpd
