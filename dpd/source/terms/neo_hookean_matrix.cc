#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

NeoHookeanMatrix::NeoHookeanMatrix(const WallMesh& mesh, double mu0) {
  const auto& tris = mesh.topology.triangles;
  const Eigen::Index n = mesh.X0.cols();
  if (mesh.triangle_h0.size() != static_cast<Eigen::Index>(tris.size()))
    throw std::runtime_error("NeoHookeanMatrix: triangle_h0 has " +
                             std::to_string(mesh.triangle_h0.size()) + " entries for " +
                             std::to_string(tris.size()) + " triangles");
  std::map<std::pair<int, int>, int> index;
  tri_.reserve(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    for (int a = 0; a < 3; ++a)
      if (v[a] < 0 || v[a] >= n)
        throw std::runtime_error("NeoHookeanMatrix: triangle " + std::to_string(t) +
                                 " has particle index " + std::to_string(v[a]) + " out of range");
    const double h0 = mesh.triangle_h0[static_cast<Eigen::Index>(t)];
    const Vector3d p[3] = {mesh.X0.col(v[0]), mesh.X0.col(v[1]), mesh.X0.col(v[2])};
    const double a0 = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(a0 > 0.0))
      throw std::runtime_error("NeoHookeanMatrix: triangle " + std::to_string(t) +
                               " has zero reference area");
    tri_.push_back(v);
    a0_.push_back(a0);
    c_.push_back(0.5 * mu0 * h0 * a0 * a0 * a0);
    e0_.push_back(1.5 * mu0 * h0 * a0);
    for (int k = 0; k < 3; ++k) {
      // angle at vertex k, opposite edge (k+1, k+2): cot = (u.w)/|u x w|
      const Vector3d u = p[(k + 1) % 3] - p[k];
      const Vector3d w = p[(k + 2) % 3] - p[k];
      const double cot = u.dot(w) / u.cross(w).norm();
      int i = v[(k + 1) % 3], j = v[(k + 2) % 3];
      if (i > j)
        std::swap(i, j);
      auto [it, inserted] = index.emplace(std::make_pair(i, j), static_cast<int>(springs_.size()));
      if (inserted) {
        springs_.push_back({i, j});
        k_.push_back(0.0);
      }
      k_[static_cast<std::size_t>(it->second)] += 0.5 * mu0 * h0 * cot;
    }
  }
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

double NeoHookeanMatrix::spring_energy(const Positions& x, std::size_t s0,
                                       std::size_t s1) const {
  double e = 0.0;
  for (std::size_t s = s0; s < s1; ++s)
    e += 0.5 * k_[s] * (x.col(springs_[s][0]) - x.col(springs_[s][1])).squaredNorm();
  return e;
}

double NeoHookeanMatrix::triangle_energy(const Positions& x, std::size_t t0,
                                         std::size_t t1) const {
  double e = 0.0;
  for (std::size_t t = t0; t < t1; ++t) {
    const auto& v = tri_[t];
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    e += c_[t] / (a * a) - e0_[t];
  }
  return e;
}

double NeoHookeanMatrix::energy(const Positions& x) const {
  double e = 0.0;
  for (std::size_t s = 0; s < springs_.size(); ++s)
    e += 0.5 * k_[s] * (x.col(springs_[s][0]) - x.col(springs_[s][1])).squaredNorm();
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    e += c_[t] / (a * a) - e0_[t];
  }
  return e;
}

void NeoHookeanMatrix::spring_forces(const Positions& x, Positions& f, std::size_t s0,
                                     std::size_t s1) const {
  for (std::size_t s = s0; s < s1; ++s) {
    const int i = springs_[s][0], j = springs_[s][1];
    const Vector3d fi = -k_[s] * (x.col(i) - x.col(j));
    f.col(i) += fi;
    f.col(j) -= fi;
  }
}

void NeoHookeanMatrix::triangle_forces(const Positions& x, Positions& f, std::size_t t0,
                                       std::size_t t1) const {
  for (std::size_t t = t0; t < t1; ++t) {
    const auto& v = tri_[t];
    const Vector3d p0 = x.col(v[0]), p1 = x.col(v[1]), p2 = x.col(v[2]);
    const Vector3d n = (p1 - p0).cross(p2 - p0);
    // f_k = -dU/dA dA/dx_k, dU/dA = -2c/A^3 = -16 c/|n|^3, dA/dx_k = n x e_k / (2|n|):
    // f_k = 8 c / |n|^4 (n x e_k), no square root
    const double nn2 = n.squaredNorm();
    const double k = 8.0 * c_[t] / (nn2 * nn2);
    f.col(v[0]) += k * n.cross(p2 - p1);
    f.col(v[1]) += k * n.cross(p0 - p2);
    f.col(v[2]) += k * n.cross(p1 - p0);
  }
}

void NeoHookeanMatrix::add_forces(const Positions& x, Positions& f) const {
  spring_forces(x, f, 0, springs_.size());
  triangle_forces(x, f, 0, tri_.size());
}

bool NeoHookeanMatrix::partition(const BlockPartition& p) {
  spring_groups_.build(p, springs_);
  triangle_groups_.build(p, tri_);
  return true;
}

double NeoHookeanMatrix::energy_group(const Positions& x, std::size_t g) const {
  double e = 0.0;
  for (const auto& r : spring_groups_.runs(g))
    e += spring_energy(x, r[0], r[1]);
  for (const auto& r : triangle_groups_.runs(g))
    e += triangle_energy(x, r[0], r[1]);
  return e;
}

void NeoHookeanMatrix::add_forces_group(const Positions& x, Positions& f, std::size_t g) const {
  for (const auto& r : spring_groups_.runs(g))
    spring_forces(x, f, r[0], r[1]);
  for (const auto& r : triangle_groups_.runs(g))
    triangle_forces(x, f, r[0], r[1]);
}

void NeoHookeanMatrix::add_hessian_group(const Positions& x, Triplets& hessian,
                                         std::size_t g) const {
  hessian.reserve(hessian.size() + 36 * spring_groups_.size(g) + 81 * triangle_groups_.size(g));
  for (const auto& r : spring_groups_.runs(g))
    spring_hessian(hessian, r[0], r[1]);
  for (const auto& r : triangle_groups_.runs(g))
    triangle_hessian(x, hessian, r[0], r[1]);
}

double NeoHookeanMatrix::stiffness_bound(const Positions& x) const {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    scratch_[static_cast<std::size_t>(springs_[s][0])] += std::abs(k_[s]);
    scratch_[static_cast<std::size_t>(springs_[s][1])] += std::abs(k_[s]);
  }
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    const double d1 = 2.0 * c_[t] / (a * a * a), d2 = 6.0 * c_[t] / (a * a * a * a);
    for (int k = 0; k < 3; ++k) {
      const double e2 = (p[(k + 2) % 3] - p[(k + 1) % 3]).squaredNorm();
      // |d2 gA gA^T + d1 H_A(kk)| <= d2 |e|^2/4 + d1 |e|^2/(4A)
      scratch_[static_cast<std::size_t>(v[k])] += 0.25 * e2 * (d2 + d1 / a);
    }
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

void NeoHookeanMatrix::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 36 * springs_.size() + 81 * tri_.size());
  spring_hessian(hessian, 0, springs_.size());
  triangle_hessian(x, hessian, 0, tri_.size());
}

void NeoHookeanMatrix::spring_hessian(Triplets& hessian, std::size_t s0, std::size_t s1) const {
  for (std::size_t s = s0; s < s1; ++s) {
    const Eigen::Matrix3d k = k_[s] * Eigen::Matrix3d::Identity();
    const int i = springs_[s][0], j = springs_[s][1];
    terms::push_block(hessian, i, i, k);
    terms::push_block(hessian, j, j, k);
    terms::push_block(hessian, i, j, -k);
    terms::push_block(hessian, j, i, -k);
  }
}

void NeoHookeanMatrix::triangle_hessian(const Positions& x, Triplets& hessian, std::size_t t0,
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
    const double d1 = -2.0 * c_[t] / (a * a * a), d2 = 6.0 * c_[t] / (a * a * a * a);
    const Eigen::Matrix<double, 9, 9> m = d2 * ga * ga.transpose() + d1 * ha;
    terms::push_triangle_matrix(hessian, v, m);
  }
}

void NeoHookeanMatrix::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                                  Eigen::Matrix3d& virial) const {
  // For a pair: sum_i (x_i - c) f_i^T = (x_i - x_j) f_i^T; triangle: sum_i x_i f_i^T (sum f = 0).
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const int i = springs_[s][0], j = springs_[s][1];
    const double w = 0.5 * (weight[i] + weight[j]);
    const Vector3d d = x.col(i) - x.col(j);
    virial -= (w * k_[s]) * d * d.transpose();
  }
  Vector3d g[3];
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = terms::triangle_area_gradient(p[0], p[1], p[2], g);
    const double w = (weight[v[0]] + weight[v[1]] + weight[v[2]]) / 3.0;
    const double dua = -2.0 * c_[t] / (a * a * a);
    const Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    for (int k = 0; k < 3; ++k)
      virial -= (w * dua) * (p[k] - c) * g[k].transpose();
  }
}

void NeoHookeanMatrix::for_each_element_virial(const Positions& x,
                                               const ElementVirialSink& sink) const {
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const Vector3d d = x.col(springs_[s][0]) - x.col(springs_[s][1]);
    sink(springs_[s].data(), 2, -k_[s] * d * d.transpose());
  }
  Vector3d g[3];
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const Vector3d p[3] = {x.col(v[0]), x.col(v[1]), x.col(v[2])};
    const double a = terms::triangle_area_gradient(p[0], p[1], p[2], g);
    const double dua = -2.0 * c_[t] / (a * a * a);
    const Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k)
      w -= dua * (p[k] - c) * g[k].transpose();
    sink(v.data(), 3, w);
  }
}

std::optional<std::string> NeoHookeanMatrix::check(const Positions& x) const {
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const auto& v = tri_[t];
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    if (!(a > 1e-12 * a0_[t]) || !std::isfinite(a)) {
      std::ostringstream s;
      s << "neo_hookean_matrix: triangle " << t << " (particles " << v[0] << ", " << v[1] << ", "
        << v[2] << ") collapsed: area " << a << " of reference " << a0_[t];
      return s.str();
    }
  }
  return std::nullopt;
}

} // namespace mesowall::dpd
