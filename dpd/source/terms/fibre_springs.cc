#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include "pair_bond_term_impl.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

namespace {

constexpr double cap = FibreSprings::exponent_cap();

/// e^cap, the guard's scale.
double exp_cap() {
  static const double ec = std::exp(cap);
  return ec;
}

/// g(s) = e^s for s <= cap, else its second-order Taylor continuation e^cap (1 + d + d^2/2),
/// d = s - cap: g'(s) (first), and g''(s) (second).
inline double guarded_exp_d1(double s) {
  return s <= cap ? std::exp(s) : exp_cap() * (1.0 + (s - cap));
}
inline double guarded_exp_d2(double s, double g1) {
  return s <= cap ? g1 : exp_cap();
}

/// V0 k1/(2 k2) (g(s) - 1) at strain e, s = k2 e^2; for small s E^2/2 * expm1(s)/s (exact limit
/// k2 -> 0).
inline double guarded_energy(double v0k1, double k2, double e, double s) {
  if (s <= cap)
    return 0.5 * v0k1 * e * e * (s > 1e-300 ? std::expm1(s) / s : 1.0);
  const double d = s - cap;
  return 0.5 * v0k1 * (exp_cap() * (1.0 + d + 0.5 * d * d) - 1.0) / k2;
}

/// The HGO law of one taut bond from lam2 = lambda^2 > 1, its only copy:
/// U = V0 k1/(2 k2) (g(k2 E^2) - 1), E = lambda^2 - 1, with g(s) = e^s for s <= cap, else
/// e^cap (1 + d + d^2/2), d = s - cap. Gives c1 = (dU/dl)/l = 2 k1 V0 E g'/l0^2 (no square root:
/// the force loop passes |d|^2/l0^2), and when asked the energy phi and d2 = d2U/dl2.
template <bool Energy, bool Second>
inline void hgo_law(double lam2, double inv_l0, double inv_l0_sq, double v0k1, double k2,
                    double& phi, double& c1, double& d2) {
  const double e = lam2 - 1.0;
  const double s = k2 * e * e;
  const double g1 = guarded_exp_d1(s);
  c1 = 2.0 * v0k1 * inv_l0_sq * e * g1;
  if constexpr (Energy)
    phi = guarded_energy(v0k1, k2, e, s);
  if constexpr (Second) {
    const double g2 = guarded_exp_d2(s, g1);
    const double c = 2.0 * v0k1 * inv_l0;
    d2 = c * inv_l0 * ((e + 2.0 * lam2) * g1 + 4.0 * k2 * lam2 * e * e * g2);
  }
}

} // namespace

void hgo_strain_law(double e, double v0k1, double k2, double& psi, double& d1, double& d2) {
  psi = d1 = d2 = 0.0;
  if (!(e > 0.0))
    return;
  const double s = k2 * e * e;
  const double g1 = guarded_exp_d1(s);
  psi = guarded_energy(v0k1, k2, e, s);
  d1 = v0k1 * e * g1;
  d2 = v0k1 * (g1 + 2.0 * k2 * e * e * guarded_exp_d2(s, g1));
}

PairLawValue FibreLawSet::at_length(std::size_t b, double l) const {
  const double lam = l * inv_l0[b];
  if (lam <= 1.0)
    return {}; // slack: no energy, no force
  PairLawValue v;
  hgo_law<true, true>(lam * lam, inv_l0[b], inv_l0_sq[b], v0k1[b], k2[b], v.u, v.d1_over_l, v.d2);
  v.engaged = true;
  return v;
}

bool FibreLawSet::force_over_length(std::size_t b, double rsq, double& c) const {
  // lambda^2 without a square root; slack bonds cost one product
  const double lam2 = rsq * inv_l0_sq[b];
  if (lam2 <= 1.0)
    return false;
  double phi, d2;
  hgo_law<false, false>(lam2, inv_l0[b], inv_l0_sq[b], v0k1[b], k2[b], phi, c, d2);
  return true;
}

double FibreLawSet::stiffness(std::size_t b, double l) const {
  // at max(l, l0) so that a slack bond still reports its tangent stiffness at l0+
  const double le = std::max(l, l0[b] * (1.0 + 1e-12));
  const PairLawValue v = at_length(b, le);
  return std::max(std::abs(v.d2), std::abs(v.d1_over_l * le) / std::max(l, 1e-300));
}

std::optional<double> FibreLawSet::violation(std::size_t b, double l) const {
  const double lam = l * inv_l0[b];
  const double e = lam * lam - 1.0;
  const double s = lam > 1.0 ? k2[b] * e * e : 0.0;
  if (!std::isfinite(lam) || s > FibreSprings::exponent_cap())
    return s;
  return std::nullopt;
}

std::string FibreLawSet::describe(std::size_t n_bad, std::size_t b, const std::array<int, 2>& pair,
                                  double worst, double l) const {
  std::ostringstream s;
  s << "fibre_springs: " << n_bad << " bond(s) beyond the exponent cap k2 E^2 > "
    << FibreSprings::exponent_cap() << " (polynomial continuation active); worst bond " << b
    << " (family " << family[b] << ", particles " << pair[0] << ", " << pair[1] << ") at stretch "
    << l * inv_l0[b] << ", k2 E^2 = " << worst;
  return s.str();
}

template class PairBondTerm<FibreLawSet>;

FibreSprings::FibreSprings(const WallMesh& mesh, std::vector<FibreLaw> laws) {
  const auto& fam = mesh.topology.fibre_families;
  if (laws.size() != fam.size())
    throw std::runtime_error("FibreSprings: " + std::to_string(laws.size()) + " laws for " +
                             std::to_string(fam.size()) + " fibre families");
  const Eigen::Index n = mesh.X0.cols();
  for (std::size_t fi = 0; fi < fam.size(); ++fi) {
    const auto& family = fam[fi];
    if (family.d_f0.size() != family.bonds.size())
      throw std::runtime_error("FibreSprings: family '" + family.name + "' has " +
                               std::to_string(family.d_f0.size()) + " d_f0 values for " +
                               std::to_string(family.bonds.size()) + " bonds");
    if (laws[fi].k2 < 0.0 || laws[fi].k1 < 0.0)
      throw std::runtime_error("FibreSprings: family '" + family.name + "' has negative k1 or k2");
    for (std::size_t b = 0; b < family.bonds.size(); ++b) {
      const auto& bd = family.bonds[b];
      if (bd[0] < 0 || bd[0] >= n || bd[1] < 0 || bd[1] >= n || bd[0] == bd[1])
        throw std::runtime_error("FibreSprings: family '" + family.name + "' bond " +
                                 std::to_string(b) + " has invalid particles");
      const double l0 = (mesh.X0.col(bd[0]) - mesh.X0.col(bd[1])).norm();
      if (!(l0 > 0.0))
        throw std::runtime_error("FibreSprings: family '" + family.name + "' bond " +
                                 std::to_string(b) + " has zero rest length");
      const double h0 = 0.5 * (mesh.h0[bd[0]] + mesh.h0[bd[1]]);
      bonds_.push_back({bd[0], bd[1]});
      law_.family.push_back(static_cast<int>(fi));
      law_.l0.push_back(l0);
      law_.inv_l0.push_back(1.0 / l0);
      law_.inv_l0_sq.push_back(law_.inv_l0.back() * law_.inv_l0.back());
      law_.v0k1.push_back(family.d_f0[b] * l0 * h0 * laws[fi].k1);
      law_.k2.push_back(laws[fi].k2);
    }
  }
  finish_bonds();
}

void FibreSprings::bond_law(std::size_t b, double l, double& phi, double& d1, double& d2) const {
  const PairLawValue v = law_.at_length(b, l);
  phi = v.u;
  d1 = v.d1_over_l * l;
  d2 = v.d2;
}

double FibreSprings::stretch(const Positions& x, std::size_t b) const {
  return (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm() * law_.inv_l0[b];
}

double FibreSprings::tension(const Positions& x, std::size_t b) const {
  const double l = (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm();
  return law_.at_length(b, l).d1_over_l * l;
}

} // namespace mesowall::dpd
