#include <mesowall/dpd/terms/layer_bonds.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

/// Calls f(b, i, j, d, l) for every intact bond b = (i, j) with d = x_j - x_i and l = |d| > 0
/// (coincident particles are skipped: the direction is undefined and the energy k L^2/2 has no
/// gradient there).
template <class F>
void for_each_stretched_bond(const std::vector<Bond>& bonds,
                             const std::vector<std::uint8_t>& intact, const Positions& x, F&& f) {
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!intact[b])
      continue;
    const int i = bonds[b][0], j = bonds[b][1];
    const Eigen::Vector3d d = x.col(j) - x.col(i);
    const double l = d.norm();
    if (l <= 0.0)
      continue;
    f(b, i, j, d, l);
  }
}

} // namespace

LayerBonds::LayerBonds(std::vector<Bond> bonds, std::vector<double> rest_length,
                       std::vector<double> k, std::vector<double> l_crit)
    : bonds_(std::move(bonds))
    , rest_(std::move(rest_length))
    , k_(std::move(k))
    , l_crit_(std::move(l_crit)) {
  const std::size_t n = bonds_.size();
  if (rest_.size() != n || k_.size() != n || l_crit_.size() != n)
    throw std::invalid_argument("LayerBonds: bonds, rest lengths, k and l_crit differ in size");
  for (std::size_t b = 0; b < n; ++b) {
    if (!(k_[b] >= 0.0) || !(rest_[b] >= 0.0) || !(l_crit_[b] > 0.0)) {
      std::ostringstream s;
      s << "LayerBonds: bond " << b << " (" << bonds_[b][0] << ", " << bonds_[b][1]
        << ") has k = " << k_[b] << ", L = " << rest_[b] << ", l_crit = " << l_crit_[b]
        << " (need k >= 0, L >= 0, l_crit > 0)";
      throw std::invalid_argument(s.str());
    }
  }
  intact_.assign(n, 1);
  broken_energy_.assign(n, 0.0);
  broken_step_.assign(n, -1);
}

double LayerBonds::extension(const Positions& x, std::size_t b) const {
  return (x.col(bonds_[b][1]) - x.col(bonds_[b][0])).norm() - rest_[b];
}

double LayerBonds::energy(const Positions& x) const {
  double e = 0.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!intact_[b])
      continue;
    const double s = extension(x, b);
    e += 0.5 * k_[b] * s * s;
  }
  return e;
}

void LayerBonds::add_forces(const Positions& x, Positions& f) const {
  for_each_stretched_bond(bonds_, intact_, x,
                          [&](std::size_t b, int i, int j, const Eigen::Vector3d& d, double l) {
                            // f_j = -k (l - L) d/l, f_i = -f_j
                            const Eigen::Vector3d fj = (-k_[b] * (l - rest_[b]) / l) * d;
                            f.col(j) += fj;
                            f.col(i) -= fj;
                          });
}

double LayerBonds::stiffness_bound(const Positions& x) const {
  // The pair Hessian [K -K; -K K] has the eigenvalues 2 eig(K), and K = k e e^T + k (1 - L/l)
  // (I - e e^T) has k along the bond and k (1 - L/l) < k across it (negative when compressed: a
  // physical buckling mode, not a limit of the explicit step). Each particle carries at most the
  // bonds listed, so 2 k_b (times the particle's bond count) bounds the positive spectrum.
  (void)x;
  std::vector<double> per_particle;
  double bound = 0.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!intact_[b])
      continue;
    for (int end : bonds_[b]) {
      const auto i = static_cast<std::size_t>(end);
      if (per_particle.size() <= i)
        per_particle.resize(i + 1, 0.0);
      per_particle[i] += 2.0 * k_[b];
      bound = std::max(bound, per_particle[i]);
    }
  }
  return bound;
}

void LayerBonds::add_hessian(const Positions& x, Triplets& hessian) const {
  // H_jj = k e e^T + k (1 - L/l)(I - e e^T); H_ii = H_jj; H_ij = H_ji = -H_jj.
  for_each_stretched_bond(
      bonds_, intact_, x, [&](std::size_t b, int i, int j, const Eigen::Vector3d& d, double l) {
        const Eigen::Vector3d e = d / l;
        const Eigen::Matrix3d P = e * e.transpose();
        const Eigen::Matrix3d K =
            k_[b] * P + k_[b] * (1.0 - rest_[b] / l) * (Eigen::Matrix3d::Identity() - P);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            const double v = K(r, c);
            hessian.emplace_back(3 * i + r, 3 * i + c, v);
            hessian.emplace_back(3 * j + r, 3 * j + c, v);
            hessian.emplace_back(3 * i + r, 3 * j + c, -v);
            hessian.emplace_back(3 * j + r, 3 * i + c, -v);
          }
      });
}

void LayerBonds::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                            Eigen::Matrix3d& virial) const {
  for_each_stretched_bond(bonds_, intact_, x,
                          [&](std::size_t b, int i, int j, const Eigen::Vector3d& d, double l) {
                            const Eigen::Vector3d fj = (-k_[b] * (l - rest_[b]) / l) * d;
                            // sum_{i in e} (x_i - c) (x) f_i = (d/2) (x) f_j + (-d/2) (x) (-f_j) =
                            // d (x) f_j
                            const double w = 0.5 * (weight[i] + weight[j]);
                            virial += w * d * fj.transpose();
                          });
}

std::optional<std::string> LayerBonds::check(const Positions& x) const {
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!intact_[b])
      continue;
    const double s = extension(x, b);
    if (!std::isfinite(s)) {
      std::ostringstream m;
      m << "layer_bonds: bond " << b << " (particles " << bonds_[b][0] << ", " << bonds_[b][1]
        << ") has a non-finite length";
      return m.str();
    }
  }
  return std::nullopt;
}

int LayerBonds::break_bonds(const Positions& x, long step) {
  int n = 0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!intact_[b])
      continue;
    const double s = extension(x, b);
    if (s > l_crit_[b]) {
      intact_[b] = 0;
      broken_energy_[b] = 0.5 * k_[b] * s * s;
      broken_step_[b] = step;
      total_broken_energy_ += broken_energy_[b];
      ++n_broken_;
      ++n;
    }
  }
  return n;
}

std::vector<Bond> LayerBonds::intact_pairs() const {
  std::vector<Bond> out;
  out.reserve(bonds_.size() - n_broken_);
  for (std::size_t b = 0; b < bonds_.size(); ++b)
    if (intact_[b])
      out.push_back(bonds_[b]);
  return out;
}

} // namespace mesowall::dpd
