#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

namespace {

/// g(s) = e^s for s <= cap, else e^cap (1 + d + d^2/2); returns g, writes g' and g''.
inline double guarded_exp(double s, double& g1, double& g2) {
  constexpr double cap = FibreSprings::exponent_cap();
  if (s <= cap) {
    const double e = std::exp(s);
    g1 = g2 = e;
    return e;
  }
  static const double ec = std::exp(cap);
  const double d = s - cap;
  g2 = ec;
  g1 = ec * (1.0 + d);
  return ec * (1.0 + d + 0.5 * d * d);
}

/// phi, phi', phi'' of one bond: U = V0 k1/(2 k2) (g(k2 E^2) - 1), E = lambda^2 - 1 (lambda > 1).
inline void law(double l, double inv_l0, double v0k1, double k2, double& phi, double& d1,
                double& d2) {
  const double lam = l * inv_l0;
  if (lam <= 1.0) {
    phi = d1 = d2 = 0.0;
    return;
  }
  const double e = lam * lam - 1.0;
  const double s = k2 * e * e;
  double g1, g2;
  const double g = guarded_exp(s, g1, g2);
  // energy: k1 V0/(2 k2) (g - 1); for small s use E^2/2 * expm1(s)/s (exact limit k2 -> 0)
  if (s <= FibreSprings::exponent_cap())
    phi = 0.5 * v0k1 * e * e * (s > 1e-300 ? std::expm1(s) / s : 1.0);
  else
    phi = 0.5 * v0k1 * (g - 1.0) / k2;
  const double c = 2.0 * v0k1 * inv_l0; // phi' = c lambda E g'(s)
  d1 = c * lam * e * g1;
  d2 = c * inv_l0 * ((e + 2.0 * lam * lam) * g1 + 4.0 * k2 * lam * lam * e * e * g2);
}

} // namespace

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
      family_.push_back(static_cast<int>(fi));
      l0_.push_back(l0);
      inv_l0_.push_back(1.0 / l0);
      v0k1_.push_back(family.d_f0[b] * l0 * h0 * laws[fi].k1);
      k2_.push_back(laws[fi].k2);
    }
  }
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

void FibreSprings::bond_law(std::size_t b, double l, double& phi, double& d1, double& d2) const {
  law(l, inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
}

double FibreSprings::stretch(const Positions& x, std::size_t b) const {
  return (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm() * inv_l0_[b];
}

double FibreSprings::tension(const Positions& x, std::size_t b) const {
  double phi, d1, d2;
  law((x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm(), inv_l0_[b], v0k1_[b], k2_[b], phi, d1,
      d2);
  return d1;
}

double FibreSprings::energy(const Positions& x) const {
  double e = 0.0, phi, d1, d2;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const double l = (x.col(bonds_[b][0]) - x.col(bonds_[b][1])).norm();
    law(l, inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
    e += phi;
  }
  return e;
}

void FibreSprings::add_forces(const Positions& x, Positions& f) const {
  constexpr double cap = exponent_cap();
  static const double ec = std::exp(cap);
  const double* xp = x.data();
  double* fp = f.data();
  const std::array<int, 2>* bd = bonds_.data();
  const double *il0 = inv_l0_.data(), *v0k1 = v0k1_.data(), *k2 = k2_.data();
  const std::size_t n_b = bonds_.size();
  for (std::size_t b = 0; b < n_b; ++b) {
    const int i = 3 * bd[b][0], j = 3 * bd[b][1];
    const double dx = xp[i] - xp[j], dy = xp[i + 1] - xp[j + 1], dz = xp[i + 2] - xp[j + 2];
    // lambda^2 without a square root; slack bonds cost one dot product
    const double il2 = il0[b] * il0[b];
    const double lam2 = (dx * dx + dy * dy + dz * dz) * il2;
    if (lam2 <= 1.0)
      continue;
    const double e = lam2 - 1.0, s = k2[b] * e * e;
    const double g1 = s <= cap ? std::exp(s) : ec * (1.0 + (s - cap));
    // phi'/l = 2 k1 V0 lambda E g'/(l0 l) = 2 k1 V0 E g' / l0^2
    const double c = -2.0 * v0k1[b] * il2 * e * g1;
    fp[i] += c * dx;
    fp[i + 1] += c * dy;
    fp[i + 2] += c * dz;
    fp[j] -= c * dx;
    fp[j + 1] -= c * dy;
    fp[j + 2] -= c * dz;
  }
}

double FibreSprings::stiffness_bound(const Positions& x) const {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  double phi, d1, d2;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const double l = (x.col(i) - x.col(j)).norm();
    // evaluate at max(l, l0) so that a slack bond still reports its tangent stiffness at l0+
    law(std::max(l, l0_[b] * (1.0 + 1e-12)), inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
    const double k = std::max(std::abs(d2), std::abs(d1) / std::max(l, 1e-300));
    scratch_[static_cast<std::size_t>(i)] += k;
    scratch_[static_cast<std::size_t>(j)] += k;
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

void FibreSprings::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 36 * bonds_.size());
  double phi, d1, d2;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const Vector3d d = x.col(i) - x.col(j);
    const double l = d.norm();
    if (l * inv_l0_[b] <= 1.0)
      continue;
    law(l, inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
    terms::push_pair_hessian(hessian, i, j, d / l, d2, d1 / l);
  }
}

void FibreSprings::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                              Eigen::Matrix3d& virial) const {
  double phi, d1, d2;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const int i = bonds_[b][0], j = bonds_[b][1];
    const Vector3d d = x.col(i) - x.col(j);
    const double l = d.norm();
    if (l * inv_l0_[b] <= 1.0)
      continue;
    law(l, inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
    // (x_i - x_j) f_i^T with f_i = -(phi'/l) d
    virial -= (0.5 * (weight[i] + weight[j]) * d1 / l) * d * d.transpose();
  }
}

void FibreSprings::for_each_element_virial(const Positions& x,
                                           const ElementVirialSink& sink) const {
  double phi, d1, d2;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const Vector3d d = x.col(bonds_[b][0]) - x.col(bonds_[b][1]);
    const double l = d.norm();
    if (l * inv_l0_[b] <= 1.0)
      continue;
    law(l, inv_l0_[b], v0k1_[b], k2_[b], phi, d1, d2);
    sink(bonds_[b].data(), 2, (-d1 / l) * d * d.transpose());
  }
}

std::optional<std::string> FibreSprings::check(const Positions& x) const {
  std::size_t n_bad = 0, first = 0;
  double worst = 0.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const Vector3d d = x.col(bonds_[b][0]) - x.col(bonds_[b][1]);
    const double lam = d.norm() * inv_l0_[b];
    const double e = lam * lam - 1.0;
    const double s = lam > 1.0 ? k2_[b] * e * e : 0.0;
    if (!std::isfinite(lam) || s > exponent_cap()) {
      if (n_bad == 0 || !(s <= worst)) {
        first = b;
        worst = std::isfinite(s) ? s : worst;
      }
      ++n_bad;
    }
  }
  if (n_bad == 0)
    return std::nullopt;
  std::ostringstream s;
  s << "fibre_springs: " << n_bad << " bond(s) beyond the exponent cap k2 E^2 > " << exponent_cap()
    << " (polynomial continuation active); worst bond " << first << " (family " << family_[first]
    << ", particles " << bonds_[first][0] << ", " << bonds_[first][1] << ") at stretch "
    << stretch(x, first) << ", k2 E^2 = " << worst;
  return s.str();
}

} // namespace mesowall::dpd
