#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/terms/term_geometry.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>
#include <mesowall/dpd/threads.h>

#include "pair_bond_term_impl.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Vector3d;

namespace {

inline double w_of(double x) {
  return 0.25 / ((1.0 - x) * (1.0 - x)) - 0.25 + x;
}
inline double dw_of(double x) {
  return 0.5 / ((1.0 - x) * (1.0 - x) * (1.0 - x)) + 1.0;
}

/// The law of one spring, its only copy: u = U (when Energy), d1 = dU/dl, d2 = d2U/dl2 (when
/// Second) at length l, and il = 1/l, for POW exponent M (2 or 1; 0: any m through std::pow).
/// Branch free (the guard is a min), so that the blocked force loop, which asks for d1 only,
/// vectorizes its square root and division: one division per spring, 1/l and 1/(1-x) from
/// q = 1/(l (1-x_c)), x_c = min(x, x_g) (beyond the guard 1/l = (1-x_g) q, within round-off of
/// 1/l). Beyond x_g the WLC part continues as its second-order Taylor expansion at x_g, so
/// w(x_c) + w'(x_g)(x - x_c) is w(x) up to x_g (the second part is exactly 0) and its linear
/// continuation beyond.
template <int M, bool Energy, bool Second>
MESOWALL_SIMD_BODY void wlc_pow_law(double l, double inv_lmax, double lmax, double a, double kp,
                                    double m, double& u, double& d1, double& d2, double& il) {
  constexpr double xg = WlcPowSprings::guard_x();
  const double dwg = dw_of(xg);
  const double xr = l * inv_lmax;
  const double xc = std::min(xr, xg);
  const double q = 1.0 / (l * (1.0 - xc)); // 1/(l (1-x_c))
  il = (1.0 - xc) * q;                     // 1/l
  const double om = l * q;                 // 1/(1-x_c)
  const double wc = 0.25 * om * om - 0.25 + xc;
  d1 = a * (wc + dwg * (xr - xc));
  if constexpr (Energy) {
    const double dx = xr - xc;
    u = a * lmax * (0.25 * (3.0 * xc * xc - 2.0 * xc * xc * xc) * om + wc * dx + 0.5 * dwg * dx * dx);
  }
  if constexpr (Second)
    d2 = a * (0.5 * om * om * om + 1.0) * inv_lmax;
  if constexpr (M == 2) {
    d1 -= kp * il * il;
    if constexpr (Energy)
      u += kp * il;
    if constexpr (Second)
      d2 += 2.0 * kp * il * il * il;
  } else if constexpr (M == 1) {
    d1 -= kp * il;
    if constexpr (Energy)
      u -= kp * std::log(l);
    if constexpr (Second)
      d2 += kp * il * il;
  } else {
    const double lm = std::pow(l, -m); // l^-m
    d1 -= kp * lm;
    if constexpr (Energy)
      u += kp * lm * l / (m - 1.0);
    if constexpr (Second)
      d2 += m * kp * lm * il;
  }
}

/// wlc_pow_law with energy and second derivative for the exponent m.
inline void wlc_pow_law_all(double l, double inv_lmax, double lmax, double a, double kp, double m,
                            double& u, double& d1, double& d2, double& il) {
  if (m == 2.0)
    wlc_pow_law<2, true, true>(l, inv_lmax, lmax, a, kp, m, u, d1, d2, il);
  else if (m == 1.0)
    wlc_pow_law<1, true, true>(l, inv_lmax, lmax, a, kp, m, u, d1, d2, il);
  else
    wlc_pow_law<0, true, true>(l, inv_lmax, lmax, a, kp, m, u, d1, d2, il);
}

} // namespace

PairLawValue WlcPowLaw::at_length(std::size_t s, double l) const {
  double u, d1, d2, il;
  wlc_pow_law_all(l, inv_lmax[s], lmax[s], a[s], kp[s], m, u, d1, d2, il);
  return {u - u0[s], d1 * il, d2, true}; // energy relative to the spring's rest state
}

double WlcPowLaw::stiffness(std::size_t s, double l) const {
  const PairLawValue v = at_length(s, l);
  return std::max(std::abs(v.d2), std::abs(v.d1_over_l));
}

std::optional<double> WlcPowLaw::violation(std::size_t s, double l) const {
  const double xr = l / lmax[s];
  if (!std::isfinite(xr) || xr >= WlcPowSprings::guard_x() || !(l > 0.0))
    return xr;
  return std::nullopt;
}

std::string WlcPowLaw::describe(std::size_t n_bad, std::size_t s, const std::array<int, 2>& pair,
                                double worst, double) const {
  std::ostringstream o;
  o << "wlc_pow_springs: " << n_bad << " spring(s) at x = l/l_max >= " << WlcPowSprings::guard_x()
    << " (linear continuation of the WLC force active) or degenerate; worst spring " << s
    << " (particles " << pair[0] << ", " << pair[1] << ") at x = " << worst
    << ", l/l0 = " << worst * ratio;
  return o.str();
}

WlcPowSprings::WlcPowSprings(const WallMesh& mesh, double mu0, double l_max_ratio, double m)
    : mu0_(mu0) {
  if (!(l_max_ratio > 1.0))
    throw std::runtime_error("WlcPowSprings: l_max_ratio must be > 1, got " +
                             std::to_string(l_max_ratio));
  if (!(m > 0.0))
    throw std::runtime_error("WlcPowSprings: POW exponent m must be > 0, got " + std::to_string(m));
  const double x0 = 1.0 / l_max_ratio;
  if (x0 >= guard_x())
    throw std::runtime_error("WlcPowSprings: x0 = l0/l_max beyond the guard");
  law_.m = m;
  law_.ratio = l_max_ratio;
  const double w0 = w_of(x0);
  const double b = x0 / (2.0 * std::pow(1.0 - x0, 3)) - 0.25 / ((1.0 - x0) * (1.0 - x0)) + 0.25;
  const double coef = 4.0 / (std::sqrt(3.0) * (b + (m + 1.0) * w0));
  const Eigen::Index n = mesh.X0.cols();
  for (std::size_t s = 0; s < mesh.topology.matrix_edges.size(); ++s) {
    const auto& e = mesh.topology.matrix_edges[s];
    if (e[0] < 0 || e[0] >= n || e[1] < 0 || e[1] >= n || e[0] == e[1])
      throw std::runtime_error("WlcPowSprings: matrix edge " + std::to_string(s) +
                               " has invalid particles");
    const double l0 = (mesh.X0.col(e[0]) - mesh.X0.col(e[1])).norm();
    if (!(l0 > 0.0))
      throw std::runtime_error("WlcPowSprings: matrix edge " + std::to_string(s) +
                               " has zero rest length");
    bonds_.push_back({e[0], e[1]});
    l0_.push_back(l0);
    law_.lmax.push_back(l_max_ratio * l0);
    law_.inv_lmax.push_back(1.0 / (l_max_ratio * l0));
  }
  const std::size_t n_s = bonds_.size();
  law_.a.assign(n_s, 0.0);
  law_.kp.assign(n_s, 0.0);
  law_.u0.assign(n_s, 0.0);
  alpha_.resize(n_s);
  beta_.resize(n_s);
  gamma_.resize(n_s);
  // Area share of each spring: eq. 2.9 is the modulus of a lattice in which every spring borders
  // two triangles; a spring on a free boundary (one triangle) represents half that area, so it
  // gets half of a (and of k_p: still zero force at l0), as the boundary edge of the neo_hookean
  // network gets one cotangent. Springs not on any triangle (bare test meshes) keep the full a.
  std::map<std::pair<int, int>, int> n_triangles;
  for (const auto& t : mesh.topology.triangles)
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      ++n_triangles[{std::min(i, j), std::max(i, j)}];
    }
  share_.assign(bonds_.size(), 1.0);
  for (std::size_t s = 0; s < bonds_.size(); ++s) {
    const auto it = n_triangles.find(
        {std::min(bonds_[s][0], bonds_[s][1]), std::max(bonds_[s][0], bonds_[s][1])});
    if (it != n_triangles.end() && it->second == 1)
      share_[s] = 0.5;
  }
  for (std::size_t s = 0; s < bonds_.size(); ++s) {
    // eq. 2.9 with k_p = a w(x0) l0^m:  h mu0 = sqrt3 a/(4 l0) [B(x0) + (m+1) w(x0)], times the
    // spring's area share
    alpha_[s] = mu0_ * l0_[s] * coef * share_[s];
    beta_[s] = w0 * std::pow(l0_[s], m);
    double d1, d2, il;
    wlc_pow_law_all(l0_[s], law_.inv_lmax[s], law_.lmax[s], 1.0, beta_[s], m, gamma_[s], d1, d2,
                    il); // energy at l0 per unit a
  }
  for (std::size_t s = 0; s < bonds_.size(); ++s)
    set_coefficients(s, 0.5 * (mesh.h0[bonds_[s][0]] + mesh.h0[bonds_[s][1]]));
  n_particles_ = static_cast<std::size_t>(n);
  finish_bonds();
}

void WlcPowSprings::set_coefficients(std::size_t s, double h) {
  const double a = h * alpha_[s];
  law_.a[s] = a;
  law_.kp[s] = a * beta_[s];
  law_.u0[s] = a * gamma_[s];
}

void WlcPowSprings::update_coefficients(const Particles& particles) {
  if (particles.thickness.size() < static_cast<Eigen::Index>(n_particles_))
    throw std::runtime_error("WlcPowSprings::update_coefficients: particles.thickness has " +
                             std::to_string(particles.thickness.size()) + " entries for " +
                             std::to_string(n_particles_) + " particles");
  const double* h = particles.thickness.data();
  const std::array<int, 2>* sp = bonds_.data();
  const double *alpha = alpha_.data(), *beta = beta_.data(), *gamma = gamma_.data();
  double *a = law_.a.data(), *kp = law_.kp.data(), *u0 = law_.u0.data();
  parallel_chunks(bonds_.size(), refresh_chunk, [&](std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const double as = 0.5 * (h[sp[s][0]] + h[sp[s][1]]) * alpha[s];
      a[s] = as;
      kp[s] = as * beta[s];
      u0[s] = as * gamma[s];
    }
  });
}

void WlcPowSprings::spring_law(std::size_t s, double l, double& u, double& d1, double& d2) const {
  double il;
  wlc_pow_law_all(l, law_.inv_lmax[s], law_.lmax[s], law_.a[s], law_.kp[s], law_.m, u, d1, d2, il);
}

namespace {

/// The add_forces loop for POW exponent M (2 or 1; 0: any m through std::pow), in blocks of
/// `block` springs: (1) gather the bond vectors, (2) dU/dl / l of every spring of the block on
/// contiguous arrays through wlc_pow_law (branch free), so that the compiler vectorizes its
/// square root and division (-fno-math-errno, dpd/CMakeLists.txt), (3) scatter.
template <int M>
MESOWALL_SIMD_BODY void wlc_pow_forces_body(std::size_t n_s, const std::array<int, 2>* sp,
                                            const double* inv_lmax, const double* a,
                                            const double* kp, double m, const double* x,
                                            double* f) {
  constexpr std::size_t block = 256;
  alignas(64) double bx[block], by[block], bz[block], bc[block];
  for (std::size_t s0 = 0; s0 < n_s; s0 += block) {
    const std::size_t nb = std::min(block, n_s - s0);
    const std::array<int, 2>* spb = sp + s0;
    for (std::size_t k = 0; k < nb; ++k) {
      const int i = 3 * spb[k][0], j = 3 * spb[k][1];
      bx[k] = x[i] - x[j];
      by[k] = x[i + 1] - x[j + 1];
      bz[k] = x[i + 2] - x[j + 2];
    }
    const double *ilm = inv_lmax + s0, *ab = a + s0, *kpb = kp + s0;
    for (std::size_t k = 0; k < nb; ++k) {
      const double l = std::sqrt(bx[k] * bx[k] + by[k] * by[k] + bz[k] * bz[k]);
      double u = 0.0, d1 = 0.0, d2 = 0.0, il = 0.0;
      wlc_pow_law<M, false, false>(l, ilm[k], 0.0, ab[k], kpb[k], m, u, d1, d2, il);
      bc[k] = -d1 * il;
    }
    // The springs are sorted by their first particle: its force is summed in registers over the
    // run of springs that share it and stored once (no store-to-load chain through f[i]).
    std::size_t k = 0;
    while (k < nb) {
      const int p = spb[k][0], i = 3 * p;
      double fx = 0.0, fy = 0.0, fz = 0.0;
      for (; k < nb && spb[k][0] == p; ++k) {
        const int j = 3 * spb[k][1];
        const double c = bc[k];
        const double gx = c * bx[k], gy = c * by[k], gz = c * bz[k];
        fx += gx;
        fy += gy;
        fz += gz;
        f[j] -= gx;
        f[j + 1] -= gy;
        f[j + 2] -= gz;
      }
      f[i] += fx;
      f[i + 1] += fy;
      f[i + 2] += fz;
    }
  }
}

#if MESOWALL_SIMD_HAVE_AVX2
template <int M>
MESOWALL_SIMD_AVX2 void wlc_pow_forces_avx2(std::size_t n_s, const std::array<int, 2>* sp,
                                            const double* inv_lmax, const double* a,
                                            const double* kp, double m, const double* x,
                                            double* f) {
  wlc_pow_forces_body<M>(n_s, sp, inv_lmax, a, kp, m, x, f);
}
#endif

/// wlc_pow_forces_body built for AVX2 or the baseline (simd.h).
template <int M>
void wlc_pow_forces(std::size_t n_s, const std::array<int, 2>* sp, const double* inv_lmax,
                    const double* a, const double* kp, double m, const double* x, double* f) {
#if MESOWALL_SIMD_HAVE_AVX2
  if (simd::use_avx2()) {
    wlc_pow_forces_avx2<M>(n_s, sp, inv_lmax, a, kp, m, x, f);
    return;
  }
#endif
  wlc_pow_forces_body<M>(n_s, sp, inv_lmax, a, kp, m, x, f);
}

} // namespace

void WlcPowLaw::add_forces(const std::array<int, 2>* springs, std::size_t s0, std::size_t n_s,
                           const double* x, double* f) const {
  const std::array<int, 2>* sp = springs + s0;
  const double *il = inv_lmax.data() + s0, *as = a.data() + s0, *kps = kp.data() + s0;
  if (m == 2.0)
    wlc_pow_forces<2>(n_s, sp, il, as, kps, m, x, f);
  else if (m == 1.0)
    wlc_pow_forces<1>(n_s, sp, il, as, kps, m, x, f);
  else
    wlc_pow_forces<0>(n_s, sp, il, as, kps, m, x, f);
}

template class PairBondTerm<WlcPowLaw>;

} // namespace mesowall::dpd
