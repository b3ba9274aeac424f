#include <mesowall/dpd/thickness.h>

#include <Eigen/Geometry>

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
  inc_start_.assign(static_cast<std::size_t>(n_particles_) + 1, 0);
  for (Eigen::Index p = 0; p < n_particles_; ++p)
    inc_start_[p + 1] = inc_start_[p] + count[static_cast<std::size_t>(p)];
  inc_tri_.resize(static_cast<std::size_t>(inc_start_.back()));
  std::vector<int> fill(inc_start_.begin(), inc_start_.end() - 1);
  for (Eigen::Index t = 0; t < n_t; ++t)
    for (int k = 0; k < 3; ++k)
      inc_tri_[static_cast<std::size_t>(fill[tri_[3 * t + k]]++)] = static_cast<int>(t);

  std::vector<bool> bound(static_cast<std::size_t>(n_particles_), false);
  for (const auto& b : topo.bindings) {
    if (b.particle < 0 || b.particle >= n_particles_ || b.triangle < 0 || b.triangle >= n_t)
      throw std::runtime_error("ThicknessField: binding of particle " + std::to_string(b.particle) +
                               " to triangle " + std::to_string(b.triangle) + " out of range");
    fibre_particle_.push_back(b.particle);
    for (int k = 0; k < 3; ++k)
      fibre_vertex_.push_back(tri_[3 * b.triangle + k]);
    bound[static_cast<std::size_t>(b.particle)] = true;
  }
  for (Eigen::Index p = 0; p < n_particles_; ++p)
    if (count[static_cast<std::size_t>(p)] == 0 && !bound[static_cast<std::size_t>(p)])
      isolated_.push_back(static_cast<int>(p));
}

void ThicknessField::triangle_areas(const Positions& x, Eigen::VectorXd& areas) const {
  const Eigen::Index n_t = area0_.size();
  areas.resize(n_t);
  const int* t = tri_.data();
  for (Eigen::Index k = 0; k < n_t; ++k, t += 3)
    areas[k] = area_of(x, t[0], t[1], t[2]);
}

void ThicknessField::compute(const Positions& x, Eigen::VectorXd& hp, Eigen::VectorXd& ht) const {
  if (x.cols() != n_particles_)
    throw std::runtime_error("ThicknessField::compute: " + std::to_string(x.cols()) +
                             " positions for " + std::to_string(n_particles_) + " particles");
  const Eigen::Index n_t = area0_.size();
  ht.resize(n_t);
  hp.resize(n_particles_);
  const int* t = tri_.data();
  for (Eigen::Index k = 0; k < n_t; ++k, t += 3)
    ht[k] = h0A0_[k] / area_of(x, t[0], t[1], t[2]);
  // Matrix particles: mean over incident triangles.
  for (Eigen::Index p = 0; p < n_particles_; ++p) {
    const int b = inc_start_[p], e = inc_start_[p + 1];
    if (b == e)
      continue;
    double sum = 0.0;
    for (int q = b; q < e; ++q)
      sum += ht[inc_tri_[q]];
    hp[p] = sum / (e - b);
  }
  // Fibre particles: eqs. 2.4-2.5 (the bound triangle's vertex thicknesses are final above).
  const std::size_t n_b = fibre_particle_.size();
  for (std::size_t k = 0; k < n_b; ++k) {
    const int f = fibre_particle_[k];
    const int* v = &fibre_vertex_[3 * k];
    const double d0 = (x.col(f) - x.col(v[0])).norm();
    const double d1 = (x.col(f) - x.col(v[1])).norm();
    const double d2 = (x.col(f) - x.col(v[2])).norm();
    const double D = d0 + d1 + d2;
    if (D > 0.0) {
      const double inv = 0.5 / D;
      hp[f] = ((D - d0) * hp[v[0]] + (D - d1) * hp[v[1]] + (D - d2) * hp[v[2]]) * inv;
    } else {
      hp[f] = (hp[v[0]] + hp[v[1]] + hp[v[2]]) / 3.0;
    }
  }
  for (int p : isolated_)
    hp[p] = h0_particle_[p];
}

} // namespace mesowall::dpd
