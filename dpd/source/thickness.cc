#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/thickness.h>
#include <mesowall/dpd/threads.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mesowall::dpd {

namespace {

inline double area_of(const Positions& x, int a, int b, int c) {
  const Eigen::Vector3d e1 = x.col(b) - x.col(a);
  const Eigen::Vector3d e2 = x.col(c) - x.col(a);
  return 0.5 * e1.cross(e2).norm();
}

} // namespace

ThicknessField::ThicknessField(const WallMesh& mesh) {
  const auto& topo = mesh.topology;
  n_particles_ = mesh.X0.cols();
  const auto n_t = static_cast<Eigen::Index>(topo.triangles.size());
  if (mesh.triangle_h0.size() != n_t)
    throw std::runtime_error("ThicknessField: triangle_h0 has " +
                             std::to_string(mesh.triangle_h0.size()) + " entries for " +
                             std::to_string(n_t) + " triangles");
  if (mesh.h0.size() != n_particles_)
    throw std::runtime_error("ThicknessField: h0 has " + std::to_string(mesh.h0.size()) +
                             " entries for " + std::to_string(n_particles_) + " particles");
  h0_particle_ = mesh.h0;
  tri_.reserve(3 * topo.triangles.size());
  area0_.resize(n_t);
  h0_t_ = mesh.triangle_h0;
  std::vector<int> count(static_cast<std::size_t>(n_particles_), 0);
  for (Eigen::Index t = 0; t < n_t; ++t) {
    const auto& tr = topo.triangles[static_cast<std::size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      if (tr[k] < 0 || tr[k] >= n_particles_)
        throw std::runtime_error("ThicknessField: triangle " + std::to_string(t) +
                                 " has particle index " + std::to_string(tr[k]) + " out of range");
      tri_.push_back(tr[k]);
      ++count[static_cast<std::size_t>(tr[k])];
    }
    area0_[t] = area_of(mesh.X0, tr[0], tr[1], tr[2]);
    if (!(area0_[t] > 0.0))
      throw std::runtime_error("ThicknessField: triangle " + std::to_string(t) +
                               " has zero reference area");
  }
  h0A0_ = h0_t_.cwiseProduct(area0_);
  // CSR over the particles that belong to at least one triangle.
  std::vector<int> slot(static_cast<std::size_t>(n_particles_), -1);
  inc_start_.assign(1, 0);
  for (Eigen::Index p = 0; p < n_particles_; ++p) {
    const int c = count[static_cast<std::size_t>(p)];
    if (c == 0)
      continue;
    slot[static_cast<std::size_t>(p)] = static_cast<int>(mean_particle_.size());
    mean_particle_.push_back(static_cast<int>(p));
    inv_count_.push_back(1.0 / c);
    inc_start_.push_back(inc_start_.back() + c);
  }
  inc_tri_.resize(static_cast<std::size_t>(inc_start_.back()));
  std::vector<int> fill(inc_start_.begin(), inc_start_.end() - 1);
  for (Eigen::Index t = 0; t < n_t; ++t)
    for (int k = 0; k < 3; ++k) {
      const int q = slot[static_cast<std::size_t>(tri_[static_cast<std::size_t>(3 * t + k)])];
      inc_tri_[static_cast<std::size_t>(fill[static_cast<std::size_t>(q)]++)] = static_cast<int>(t);
    }

  std::vector<bool> bound(static_cast<std::size_t>(n_particles_), false);
  for (const auto& b : topo.bindings) {
    if (b.particle < 0 || b.particle >= n_particles_ || b.triangle < 0 || b.triangle >= n_t)
      throw std::runtime_error("ThicknessField: binding of particle " + std::to_string(b.particle) +
                               " to triangle " + std::to_string(b.triangle) + " out of range");
    fibre_particle_.push_back(b.particle);
    for (int k = 0; k < 3; ++k)
      fibre_vertex_.push_back(tri_[3 * b.triangle + k]);
    bound[static_cast<std::size_t>(b.particle)] = true;
    if (count[static_cast<std::size_t>(b.particle)] > 0)
      fibre_block_ = 1; // a bound particle is a triangle vertex: keep the sequential order
  }
  for (Eigen::Index p = 0; p < n_particles_; ++p)
    if (count[static_cast<std::size_t>(p)] == 0 && !bound[static_cast<std::size_t>(p)])
      isolated_.push_back(static_cast<int>(p));
}

namespace {

// |(b - a) x (c - a)|^2 of triangle (a, b, c) (4 A^2).
inline double raw_normal_sq(const double* X, int a, int b, int c) {
  const double* pa = X + 3 * a;
  const double* pb = X + 3 * b;
  const double* pc = X + 3 * c;
  const double e1x = pb[0] - pa[0], e1y = pb[1] - pa[1], e1z = pb[2] - pa[2];
  const double e2x = pc[0] - pa[0], e2y = pc[1] - pa[1], e2z = pc[2] - pa[2];
  const double nx = e1y * e2z - e1z * e2y;
  const double ny = e1z * e2x - e1x * e2z;
  const double nz = e1x * e2y - e1y * e2x;
  return nx * nx + ny * ny + nz * nz;
}

// Area of triangle (a, b, c) from raw column-major 3 x n coordinates.
inline double raw_area(const double* X, int a, int b, int c) {
  return 0.5 * std::sqrt(raw_normal_sq(X, a, b, c));
}

inline double raw_distance_sq(const double* X, int a, int b) {
  const double* pa = X + 3 * a;
  const double* pb = X + 3 * b;
  const double dx = pb[0] - pa[0], dy = pb[1] - pa[1], dz = pb[2] - pa[2];
  return dx * dx + dy * dy + dz * dz;
}

// |n|^2 of every triangle first, then h_t = h_t0 A_t0 / (|n|/2) on contiguous arrays (the
// square roots and divisions vectorize; the same values as raw_area()).
MESOWALL_SIMD_BODY
void triangle_thickness_body(std::size_t n_t, const double* X, const int* t, const double* h0A0,
                             double* htp) {
  for (std::size_t k = 0; k < n_t; ++k, t += 3)
    htp[k] = raw_normal_sq(X, t[0], t[1], t[2]);
  for (std::size_t k = 0; k < n_t; ++k)
    htp[k] = h0A0[k] / (0.5 * std::sqrt(htp[k]));
}

// Eqs. 2.4-2.5 for nb <= 128 fibre particles fb[k] bound to the triangles with vertices v[3k..]:
// squared distances and vertex thicknesses gathered, then the weights on contiguous arrays
// (square roots, division and the D = 0 select vectorize), then stored into hp.
constexpr std::size_t fibre_kernel_block = 128;

MESOWALL_SIMD_BODY
void fibre_thickness_body(std::size_t nb, const double* X, const int* fb, const int* v,
                          double* hpp) {
  constexpr std::size_t block = fibre_kernel_block;
  alignas(64) double q0[block], q1[block], q2[block], g0[block], g1[block], g2[block], hf[block];
  for (std::size_t k = 0; k < nb; ++k, v += 3) {
    q0[k] = raw_distance_sq(X, fb[k], v[0]);
    q1[k] = raw_distance_sq(X, fb[k], v[1]);
    q2[k] = raw_distance_sq(X, fb[k], v[2]);
    g0[k] = hpp[v[0]];
    g1[k] = hpp[v[1]];
    g2[k] = hpp[v[2]];
  }
  for (std::size_t k = 0; k < nb; ++k) {
    const double d0 = std::sqrt(q0[k]), d1 = std::sqrt(q1[k]), d2 = std::sqrt(q2[k]);
    const double D = d0 + d1 + d2;
    const double w = ((D - d0) * g0[k] + (D - d1) * g1[k] + (D - d2) * g2[k]) * (0.5 / D);
    const double mean = (g0[k] + g1[k] + g2[k]) * (1.0 / 3.0);
    hf[k] = D > 0.0 ? w : mean;
  }
  for (std::size_t k = 0; k < nb; ++k)
    hpp[fb[k]] = hf[k];
}

MESOWALL_SIMD_KERNEL(triangle_thickness_kernel, triangle_thickness_body,
                     (std::size_t n_t, const double* X, const int* t, const double* h0A0,
                      double* htp),
                     (n_t, X, t, h0A0, htp))
MESOWALL_SIMD_KERNEL(fibre_thickness_block, fibre_thickness_body,
                     (std::size_t nb, const double* X, const int* fb, const int* v, double* hpp),
                     (nb, X, fb, v, hpp))

} // namespace

void ThicknessField::triangle_areas(const Positions& x, Eigen::VectorXd& areas) const {
  if (x.cols() != n_particles_)
    throw std::runtime_error("ThicknessField::triangle_areas: " + std::to_string(x.cols()) +
                             " positions for " + std::to_string(n_particles_) + " particles");
  const Eigen::Index n_t = area0_.size();
  areas.resize(n_t);
  const double* X = x.data();
  const int* t = tri_.data();
  for (Eigen::Index k = 0; k < n_t; ++k, t += 3)
    areas[k] = raw_area(X, t[0], t[1], t[2]);
}

void ThicknessField::compute(const Positions& x, Eigen::VectorXd& hp, Eigen::VectorXd& ht) const {
  if (x.cols() != n_particles_)
    throw std::runtime_error("ThicknessField::compute: " + std::to_string(x.cols()) +
                             " positions for " + std::to_string(n_particles_) + " particles");
  const Eigen::Index n_t = area0_.size();
  ht.resize(n_t);
  hp.resize(n_particles_);
  const double* X = x.data();
  const int* t = tri_.data();
  const double* h0A0 = h0A0_.data();
  double* htp = ht.data();
  // Every value below is computed alone from its inputs: the chunks of the parallel loops
  // (threads.h) do not change it.
  parallel_chunks(static_cast<std::size_t>(n_t), refresh_chunk, [&](std::size_t k0, std::size_t k1) {
    triangle_thickness_kernel(k1 - k0, X, t + 3 * k0, h0A0 + k0, htp + k0);
  });
  // Matrix particles (those in a triangle): mean over incident triangles.
  double* hpp = hp.data();
  parallel_chunks(mean_particle_.size(), refresh_chunk, [&](std::size_t q0, std::size_t q1) {
    for (std::size_t q = q0; q < q1; ++q) {
      const int b = inc_start_[q], e = inc_start_[q + 1];
      double sum = 0.0;
      for (int r = b; r < e; ++r)
        sum += htp[inc_tri_[static_cast<std::size_t>(r)]];
      hpp[mean_particle_[q]] = sum * inv_count_[q];
    }
  });
  // Fibre particles: eqs. 2.4-2.5 (the bound triangle's vertex thicknesses are final above).
  // In blocks: squared distances and vertex thicknesses gathered, then the weights on contiguous
  // arrays (square roots, division and the D = 0 select vectorize), then stored. Blocks of one
  // (a bound particle is also a vertex) stay in order.
  const std::size_t n_b = fibre_particle_.size();
  static_assert(max_fibre_block == fibre_kernel_block);
  const auto fibre_blocks = [&](std::size_t c0, std::size_t c1) {
    for (std::size_t k0 = c0; k0 < c1; k0 += fibre_block_) {
      const std::size_t nb = std::min(fibre_block_, c1 - k0);
      fibre_thickness_block(nb, X, fibre_particle_.data() + k0, fibre_vertex_.data() + 3 * k0,
                            hpp);
    }
  };
  if (fibre_block_ == max_fibre_block)
    parallel_chunks(n_b, 8 * max_fibre_block, fibre_blocks);
  else
    fibre_blocks(0, n_b);
  for (int p : isolated_)
    hpp[p] = h0_particle_[p];
}

} // namespace mesowall::dpd
