#pragma once
/// @file pair_bond_term_impl.h
/// @brief The loops of PairBondTerm<Law>; included by the source of each pair term, which
/// instantiates the template for its law (template class PairBondTerm<Law>).

#include <mesowall/dpd/terms/pair_bond_term.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>

namespace mesowall::dpd {

template <class Law>
void PairBondTerm<Law>::finish_bonds() {
  int n = 0;
  for (const auto& b : bonds_)
    n = std::max({n, b[0] + 1, b[1] + 1});
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

template <class Law>
double PairBondTerm<Law>::energy_range(const Positions& x, std::size_t b0, std::size_t b1) const {
  double e = 0.0;
  for (std::size_t b = b0; b < b1; ++b) {
    const double l = (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm();
    e += law_.at_length(b, l).u;
  }
  return e;
}

template <class Law>
double PairBondTerm<Law>::energy(const Positions& x) const {
  return energy_range(x, 0, bonds_.size());
}

template <class Law>
void PairBondTerm<Law>::forces_range(const Positions& xm, Positions& fm, std::size_t b0,
                                     std::size_t b1) const {
  if constexpr (Law::blocked_forces) {
    law_.add_forces(bonds_.data(), b0, b1 - b0, xm.data(), fm.data());
  } else {
    const double* x = xm.data();
    double* f = fm.data();
    const std::array<int, 2>* bd = bonds_.data();
    for (std::size_t b = b0; b < b1; ++b) {
      const int i = 3 * bd[b][0], j = 3 * bd[b][1];
      const double dx = x[i] - x[j], dy = x[i + 1] - x[j + 1], dz = x[i + 2] - x[j + 2];
      double c;
      if (!law_.force_over_length(b, dx * dx + dy * dy + dz * dz, c))
        continue;
      c = -c; // f_i = -(U'/l) (x_i - x_j)
      f[i] += c * dx;
      f[i + 1] += c * dy;
      f[i + 2] += c * dz;
      f[j] -= c * dx;
      f[j + 1] -= c * dy;
      f[j + 2] -= c * dz;
    }
  }
}

template <class Law>
void PairBondTerm<Law>::add_forces(const Positions& x, Positions& f) const {
  forces_range(x, f, 0, bonds_.size());
}

template <class Law>
bool PairBondTerm<Law>::partition(const BlockPartition& p) {
  groups_.build(p, bonds_);
  return true;
}

template <class Law>
double PairBondTerm<Law>::energy_group(const Positions& x, std::size_t g) const {
  double e = 0.0;
  for (const auto& r : groups_.runs(g))
    e += energy_range(x, r[0], r[1]);
  return e;
}

template <class Law>
void PairBondTerm<Law>::add_forces_group(const Positions& x, Positions& f, std::size_t g) const {
  for (const auto& r : groups_.runs(g))
    forces_range(x, f, r[0], r[1]);
}

template <class Law>
void PairBondTerm<Law>::add_hessian_group(const Positions& x, Triplets& hessian,
                                          std::size_t g) const {
  hessian.reserve(hessian.size() + 36 * groups_.size(g));
  for (const auto& r : groups_.runs(g))
    hessian_range(x, hessian, r[0], r[1]);
}

template <class Law>
double PairBondTerm<Law>::stiffness_bound(const Positions& x) const {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const double k = law_.stiffness(b, (x.col(i) - x.col(j)).norm());
    scratch_[static_cast<std::size_t>(i)] += k;
    scratch_[static_cast<std::size_t>(j)] += k;
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

template <class Law>
void PairBondTerm<Law>::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 36 * bonds_.size());
  hessian_range(x, hessian, 0, bonds_.size());
}

template <class Law>
void PairBondTerm<Law>::hessian_range(const Positions& x, Triplets& hessian, std::size_t b0,
                                      std::size_t b1) const {
  for (std::size_t b = b0; b < b1; ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const Eigen::Vector3d d = x.col(i) - x.col(j);
    const double l = d.norm();
    const PairLawValue v = law_.at_length(b, l);
    if (v.engaged)
      terms::push_pair_hessian(hessian, i, j, d / l, v.d2, v.d1_over_l);
  }
}

template <class Law>
void PairBondTerm<Law>::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                                   Eigen::Matrix3d& virial) const {
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const Eigen::Vector3d d = x.col(i) - x.col(j);
    const PairLawValue v = law_.at_length(b, d.norm());
    // (x_i - x_j) (x) f_i with f_i = -(U'/l) d
    if (v.engaged)
      virial -= (0.5 * (weight[i] + weight[j]) * v.d1_over_l) * d * d.transpose();
  }
}

template <class Law>
void PairBondTerm<Law>::for_each_element_virial(const Positions& x,
                                                const ElementVirialSink& sink) const {
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const Eigen::Vector3d d = x.col(bonds_[b][0]) - x.col(bonds_[b][1]);
    const PairLawValue v = law_.at_length(b, d.norm());
    if (v.engaged)
      sink(bonds_[b].data(), 2, -v.d1_over_l * d * d.transpose());
  }
}

template <class Law>
std::optional<std::string> PairBondTerm<Law>::check(const Positions& x) const {
  std::size_t n_bad = 0, worst_b = 0;
  double worst = 0.0, worst_l = 0.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const double l = (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm();
    const std::optional<double> s = law_.violation(b, l);
    if (!s)
      continue;
    if (n_bad == 0 || !(*s <= worst)) {
      worst_b = b;
      worst = *s;
      worst_l = l;
    }
    ++n_bad;
  }
  if (n_bad == 0)
    return std::nullopt;
  return law_.describe(n_bad, worst_b, bonds_[worst_b], worst, worst_l);
}

} // namespace mesowall::dpd
