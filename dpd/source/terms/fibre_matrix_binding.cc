#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

FibreMatrixBinding::FibreMatrixBinding(const WallMesh& mesh, double k_mf)
    : k_(k_mf) {
  const auto& tris = mesh.topology.triangles;
  const Eigen::Index n = mesh.X0.cols();
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
  for (std::size_t b = 0; b < mesh.topology.bindings.size(); ++b) {
    const auto& bd = mesh.topology.bindings[b];
    if (bd.particle < 0 || bd.particle >= n || bd.triangle < 0 ||
        bd.triangle >= static_cast<int>(tris.size()))
      throw std::runtime_error("FibreMatrixBinding: binding " + std::to_string(b) +
                               " has an invalid particle or triangle index");
    const auto& t = tris[static_cast<std::size_t>(bd.triangle)];
    p_.push_back({bd.particle, t[0], t[1], t[2]});
    w_.push_back({1.0, -bd.bary[0], -bd.bary[1], -bd.bary[2]});
    for (int k = 0; k < 4; ++k)
      diag[static_cast<std::size_t>(p_.back()[k])] += k_mf * w_.back()[k] * w_.back()[k];
  }
  // Hessian is constant: the bound (sum of diagonal blocks k w_k^2) is precomputed.
  if (!diag.empty())
    bound_ = *std::max_element(diag.begin(), diag.end());
}

void FibreMatrixBinding::set_stiffness(double k_mf) {
  if (!(k_mf > 0.0) || !std::isfinite(k_mf))
    throw std::invalid_argument("FibreMatrixBinding: k_mf must be positive and finite");
  bound_ *= k_mf / k_;
  k_ = k_mf;
}

double FibreMatrixBinding::energy(const Positions& x) const {
  return energy_range(x, 0, p_.size());
}

double FibreMatrixBinding::energy_range(const Positions& x, std::size_t b0, std::size_t b1) const {
  double e = 0.0;
  for (std::size_t b = b0; b < b1; ++b) {
    const auto& p = p_[b];
    const auto& w = w_[b];
    const Vector3d d =
        w[0] * x.col(p[0]) + w[1] * x.col(p[1]) + w[2] * x.col(p[2]) + w[3] * x.col(p[3]);
    e += 0.5 * k_ * d.squaredNorm();
  }
  return e;
}

void FibreMatrixBinding::add_forces(const Positions& x, Positions& f) const {
  forces_range(x, f, 0, p_.size());
}

bool FibreMatrixBinding::partition(const BlockPartition& p) {
  groups_.build(p, p_);
  return true;
}

double FibreMatrixBinding::energy_group(const Positions& x, std::size_t g) const {
  double e = 0.0;
  for (const auto& r : groups_.runs(g))
    e += energy_range(x, r[0], r[1]);
  return e;
}

void FibreMatrixBinding::add_forces_group(const Positions& x, Positions& f, std::size_t g) const {
  for (const auto& r : groups_.runs(g))
    forces_range(x, f, r[0], r[1]);
}

void FibreMatrixBinding::add_hessian_group(const Positions&, Triplets& hessian,
                                           std::size_t g) const {
  hessian.reserve(hessian.size() + 48 * groups_.size(g));
  for (const auto& r : groups_.runs(g))
    hessian_range(hessian, r[0], r[1]);
}

void FibreMatrixBinding::forces_range(const Positions& xm, Positions& fm, std::size_t b0,
                                      std::size_t b1) const {
  const double* x = xm.data();
  double* f = fm.data();
  for (std::size_t b = b0; b < b1; ++b) {
    const auto& p = p_[b];
    const auto& w = w_[b];
    const int i0 = 3 * p[0], i1 = 3 * p[1], i2 = 3 * p[2], i3 = 3 * p[3];
    double kd[3];
    for (int c = 0; c < 3; ++c)
      kd[c] = k_ * (w[0] * x[i0 + c] + w[1] * x[i1 + c] + w[2] * x[i2 + c] + w[3] * x[i3 + c]);
    for (int c = 0; c < 3; ++c) {
      f[i0 + c] -= w[0] * kd[c];
      f[i1 + c] -= w[1] * kd[c];
      f[i2 + c] -= w[2] * kd[c];
      f[i3 + c] -= w[3] * kd[c];
    }
  }
}

double FibreMatrixBinding::stiffness_bound(const Positions&) const {
  return bound_;
}

void FibreMatrixBinding::add_hessian(const Positions&, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 48 * p_.size());
  hessian_range(hessian, 0, p_.size());
}

void FibreMatrixBinding::hessian_range(Triplets& hessian, std::size_t b0, std::size_t b1) const {
  for (std::size_t b = b0; b < b1; ++b)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        const double v = k_ * w_[b][r] * w_[b][c];
        if (v == 0.0)
          continue;
        for (int a = 0; a < 3; ++a)
          hessian.emplace_back(3 * p_[b][r] + a, 3 * p_[b][c] + a, v);
      }
}

void FibreMatrixBinding::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                                    Eigen::Matrix3d& virial) const {
  for (std::size_t b = 0; b < p_.size(); ++b) {
    const auto& p = p_[b];
    const auto& w = w_[b];
    const Vector3d kd =
        k_ * (w[0] * x.col(p[0]) + w[1] * x.col(p[1]) + w[2] * x.col(p[2]) + w[3] * x.col(p[3]));
    const Vector3d c = 0.25 * (x.col(p[0]) + x.col(p[1]) + x.col(p[2]) + x.col(p[3]));
    const double we = 0.25 * (weight[p[0]] + weight[p[1]] + weight[p[2]] + weight[p[3]]);
    for (int k = 0; k < 4; ++k)
      virial -= (we * w[k]) * (x.col(p[k]) - c) * kd.transpose();
  }
}

void FibreMatrixBinding::for_each_element_virial(const Positions& x,
                                                 const ElementVirialSink& sink) const {
  for (std::size_t b = 0; b < p_.size(); ++b) {
    const auto& p = p_[b];
    const auto& w = w_[b];
    const Vector3d kd =
        k_ * (w[0] * x.col(p[0]) + w[1] * x.col(p[1]) + w[2] * x.col(p[2]) + w[3] * x.col(p[3]));
    const Vector3d c = 0.25 * (x.col(p[0]) + x.col(p[1]) + x.col(p[2]) + x.col(p[3]));
    Eigen::Matrix3d we = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 4; ++k)
      we -= w[k] * (x.col(p[k]) - c) * kd.transpose();
    sink(p.data(), 4, we);
  }
}

double FibreMatrixBinding::max_distance(const Positions& x) const {
  double m = 0.0;
  for (std::size_t b = 0; b < p_.size(); ++b) {
    const auto& p = p_[b];
    const auto& w = w_[b];
    m = std::max(
        m,
        (w[0] * x.col(p[0]) + w[1] * x.col(p[1]) + w[2] * x.col(p[2]) + w[3] * x.col(p[3])).norm());
  }
  return m;
}

} // namespace mesowall::dpd
