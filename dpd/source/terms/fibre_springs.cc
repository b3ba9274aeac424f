#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

/// e^s for 0 <= s <= 710 (the fibre exponent s = k2 E^2 >= 0, capped at exponent_cap()), inline
/// and branch free so that a loop over bonds vectorizes (glibc's vector exp needs -ffast-math).
/// s = k ln2 + r, k = nearest integer of s/ln2 (the 1.5 2^52 shifter: its low mantissa bits are
/// k), |r| <= ln2/2 with the two-part ln2 of fdlibm (k ln2_hi is exact for k < 2^11); e^r by
/// its Taylor polynomial of degree 13 (truncation r^14/14! < 5e-18 relative), times 2^k built in
/// the exponent bits. Error <= 1.15 ulp over [0, 300] (std::exp: 0.51; measured against expl
/// on 3e6 points); tests/dpd/test_term_fibre_springs.cc checks the forces against eq. 2.11 in
/// long double.
inline double exp_taut(double s) {
  constexpr double log2e = 1.4426950408889634074;
  constexpr double shifter = 6755399441055744.0; // 1.5 * 2^52
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double t = s * log2e + shifter;
  const double kd = t - shifter;
  const double r = (s - kd * ln2_hi) - kd * ln2_lo;
  double p = 1.0 / 6227020800.0; // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  std::uint64_t tb;
  std::memcpy(&tb, &t, sizeof tb);
  // low bits of t hold k (0 <= k < 2^51); 2^k = (k + 1023) << 52
  const std::uint64_t sb = (tb - 0x4338000000000000ULL + 1023ULL) << 52;
  double scale;
  std::memcpy(&scale, &sb, sizeof scale);
  return p * scale;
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
      inv_l0_sq_.push_back(inv_l0_.back() * inv_l0_.back());
      force_factor_.push_back(-2.0 * v0k1_.back() * inv_l0_sq_.back());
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
  // In blocks of `block` bonds (as wlc_pow_forces): (1) gather the bond vectors and lambda^2;
  // (2) the force factors on contiguous arrays, branch free (slack bonds and the exponent cap are
  // selects), with the exponential of exp_taut() so that the loop vectorizes (SSE2: two bonds per
  // instruction; the libm call was ~40 % of this term); (3) the scatter.
  constexpr double cap = exponent_cap();
  constexpr std::size_t block = 256;
  alignas(64) double bx[block], by[block], bz[block], bc[block];
  const double* xp = x.data();
  double* fp = f.data();
  const std::array<int, 2>* bd = bonds_.data();
  const double *il2 = inv_l0_sq_.data(), *cf = force_factor_.data(), *k2 = k2_.data();
  const std::size_t n_b = bonds_.size();
  for (std::size_t b0 = 0; b0 < n_b; b0 += block) {
    const std::size_t nb = std::min(block, n_b - b0);
    const std::array<int, 2>* bb = bd + b0;
    for (std::size_t k = 0; k < nb; ++k) {
      const int i = 3 * bb[k][0], j = 3 * bb[k][1];
      bx[k] = xp[i] - xp[j];
      by[k] = xp[i + 1] - xp[j + 1];
      bz[k] = xp[i + 2] - xp[j + 2];
    }
    const double *il2b = il2 + b0, *cfb = cf + b0, *k2b = k2 + b0;
    for (std::size_t k = 0; k < nb; ++k) {
      // lambda^2 without a square root
      const double lam2 = (bx[k] * bx[k] + by[k] * by[k] + bz[k] * bz[k]) * il2b[k];
      const double e = lam2 - 1.0, s = k2b[k] * e * e;
      // g'(s) = e^s (s <= cap), e^cap (1 + s - cap) beyond; for s <= cap, s - sc = 0 exactly
      const double sc = s <= cap ? s : cap;
      const double g1 = exp_taut(sc) * (1.0 + (s - sc));
      // phi'/l = 2 k1 V0 lambda E g'/(l0 l) = 2 k1 V0 E g' / l0^2; 0 for a slack bond
      const double c = cfb[k] * e * g1;
      bc[k] = lam2 <= 1.0 ? 0.0 : c;
    }
    for (std::size_t k = 0; k < nb; ++k) {
      const int i = 3 * bb[k][0], j = 3 * bb[k][1];
      const double c = bc[k];
      const double fx = c * bx[k], fy = c * by[k], fz = c * bz[k];
      fp[i] += fx;
      fp[i + 1] += fy;
      fp[i + 2] += fz;
      fp[j] -= fx;
      fp[j + 1] -= fy;
      fp[j + 2] -= fz;
    }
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
