#include <mesowall/dpd/terms/layer_bonds.h>

#include "pair_bond_term_impl.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

PairLawValue LayerBondLaw::at_length(std::size_t b, double l) const {
  if (!intact[b])
    return {};
  const double s = l - rest[b];
  PairLawValue v;
  v.u = 0.5 * k[b] * s * s;
  v.d2 = k[b];
  // coincident particles: the direction is undefined and k L^2/2 has no gradient there
  v.engaged = l > 0.0;
  if (v.engaged)
    v.d1_over_l = k[b] * s / l;
  return v;
}

bool LayerBondLaw::force_over_length(std::size_t b, double rsq, double& c) const {
  if (!intact[b] || !(rsq > 0.0))
    return false;
  const double l = std::sqrt(rsq);
  c = k[b] * (l - rest[b]) / l;
  return true;
}

double LayerBondLaw::stiffness(std::size_t b, double) const {
  return intact[b] ? 2.0 * k[b] : 0.0;
}

std::optional<double> LayerBondLaw::violation(std::size_t b, double l) const {
  if (intact[b] && !std::isfinite(l - rest[b]))
    return 0.0; // every violation equal: check() names the first
  return std::nullopt;
}

std::string LayerBondLaw::describe(std::size_t, std::size_t b, const std::array<int, 2>& pair,
                                   double, double) const {
  std::ostringstream m;
  m << "layer_bonds: bond " << b << " (particles " << pair[0] << ", " << pair[1]
    << ") has a non-finite length";
  return m.str();
}

template class PairBondTerm<LayerBondLaw>;

LayerBonds::LayerBonds(std::vector<Bond> bonds, std::vector<double> rest_length,
                       std::vector<double> k, std::vector<double> l_crit)
    : l_crit_(std::move(l_crit)) {
  bonds_ = std::move(bonds);
  law_.rest = std::move(rest_length);
  law_.k = std::move(k);
  const std::vector<double>& rest = law_.rest;
  const std::vector<double>& kb = law_.k;
  const std::size_t n = bonds_.size();
  if (rest.size() != n || kb.size() != n || l_crit_.size() != n)
    throw std::invalid_argument("LayerBonds: bonds, rest lengths, k and l_crit differ in size");
  for (std::size_t b = 0; b < n; ++b) {
    if (!(kb[b] >= 0.0) || !(rest[b] >= 0.0) || !(l_crit_[b] > 0.0)) {
      std::ostringstream s;
      s << "LayerBonds: bond " << b << " (" << bonds_[b][0] << ", " << bonds_[b][1]
        << ") has k = " << kb[b] << ", L = " << rest[b] << ", l_crit = " << l_crit_[b]
        << " (need k >= 0, L >= 0, l_crit > 0)";
      throw std::invalid_argument(s.str());
    }
  }
  law_.intact.assign(n, 1);
  finish_bonds();
  broken_energy_.assign(n, 0.0);
  broken_step_.assign(n, -1);
}

double LayerBonds::extension(const Positions& x, std::size_t b) const {
  return (x.col(bonds_[b][1]) - x.col(bonds_[b][0])).norm() - law_.rest[b];
}

int LayerBonds::break_bonds(const Positions& x, long step) {
  int n = 0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!law_.intact[b])
      continue;
    const double s = extension(x, b);
    if (s > l_crit_[b]) {
      law_.intact[b] = 0;
      broken_energy_[b] = 0.5 * law_.k[b] * s * s;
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
    if (law_.intact[b])
      out.push_back(bonds_[b]);
  return out;
}

} // namespace mesowall::dpd
