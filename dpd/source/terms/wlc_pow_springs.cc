#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/terms/term_geometry.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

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
/// U_WLC / (a l_max) as a function of x.
inline double uw_of(double x) {
  return 0.25 * (3.0 * x * x - 2.0 * x * x * x) / (1.0 - x);
}

/// u, dU/dl, d2U/dl2 of one spring.
inline void law(double l, double lmax, double a, double kp, double m, double& u, double& d1,
                double& d2) {
  constexpr double xg = WlcPowSprings::guard_x();
  const double x = l / lmax;
  if (x <= xg) {
    u = a * lmax * uw_of(x);
    d1 = a * w_of(x);
    d2 = a * dw_of(x) / lmax;
  } else {
    static const double wg = w_of(xg), dwg = dw_of(xg), ug = uw_of(xg);
    const double dx = x - xg;
    u = a * lmax * (ug + wg * dx + 0.5 * dwg * dx * dx);
    d1 = a * (wg + dwg * dx);
    d2 = a * dwg / lmax;
  }
  if (m == 1.0) {
    u -= kp * std::log(l);
    d1 -= kp / l;
    d2 += kp / (l * l);
  } else if (m == 2.0) {
    const double il = 1.0 / l;
    u += kp * il;
    d1 -= kp * il * il;
    d2 += 2.0 * kp * il * il * il;
  } else {
    const double lm = std::pow(l, -m); // l^-m
    u += kp * lm * l / (m - 1.0);
    d1 -= kp * lm;
    d2 += m * kp * lm / l;
  }
}

} // namespace

WlcPowSprings::WlcPowSprings(const WallMesh& mesh, double mu0, double l_max_ratio, double m)
    : mu0_(mu0)
    , ratio_(l_max_ratio)
    , m_(m) {
  if (!(l_max_ratio > 1.0))
    throw std::runtime_error("WlcPowSprings: l_max_ratio must be > 1, got " +
                             std::to_string(l_max_ratio));
  if (!(m > 0.0))
    throw std::runtime_error("WlcPowSprings: POW exponent m must be > 0, got " + std::to_string(m));
  const double x0 = 1.0 / l_max_ratio;
  if (x0 >= guard_x())
    throw std::runtime_error("WlcPowSprings: x0 = l0/l_max beyond the guard");
  w0_ = w_of(x0);
  const double b = x0 / (2.0 * std::pow(1.0 - x0, 3)) - 0.25 / ((1.0 - x0) * (1.0 - x0)) + 0.25;
  coef_ = 4.0 / (std::sqrt(3.0) * (b + (m + 1.0) * w0_));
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
    springs_.push_back({e[0], e[1]});
    l0_.push_back(l0);
    lmax_.push_back(l_max_ratio * l0);
    inv_lmax_.push_back(1.0 / (l_max_ratio * l0));
  }
  a_.assign(springs_.size(), 0.0);
  kp_.assign(springs_.size(), 0.0);
  u0_.assign(springs_.size(), 0.0);
  alpha_.resize(springs_.size());
  beta_.resize(springs_.size());
  gamma_.resize(springs_.size());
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
  share_.assign(springs_.size(), 1.0);
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const auto it = n_triangles.find(
        {std::min(springs_[s][0], springs_[s][1]), std::max(springs_[s][0], springs_[s][1])});
    if (it != n_triangles.end() && it->second == 1)
      share_[s] = 0.5;
  }
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    // eq. 2.9 with k_p = a w(x0) l0^m:  h mu0 = sqrt3 a/(4 l0) [B(x0) + (m+1) w(x0)], times the
    // spring's area share
    alpha_[s] = mu0_ * l0_[s] * coef_ * share_[s];
    beta_[s] = w0_ * std::pow(l0_[s], m_);
    double d1, d2;
    law(l0_[s], lmax_[s], 1.0, beta_[s], m_, gamma_[s], d1, d2); // energy at l0 per unit a
  }
  for (std::size_t s = 0; s < springs_.size(); ++s)
    set_coefficients(s, 0.5 * (mesh.h0[springs_[s][0]] + mesh.h0[springs_[s][1]]));
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

void WlcPowSprings::set_coefficients(std::size_t s, double h) {
  const double a = h * alpha_[s];
  a_[s] = a;
  kp_[s] = a * beta_[s];
  u0_[s] = a * gamma_[s];
}

void WlcPowSprings::update_coefficients(const Particles& particles) {
  if (particles.thickness.size() < static_cast<Eigen::Index>(scratch_.size()))
    throw std::runtime_error("WlcPowSprings::update_coefficients: particles.thickness has " +
                             std::to_string(particles.thickness.size()) + " entries for " +
                             std::to_string(scratch_.size()) + " particles");
  const double* h = particles.thickness.data();
  const std::array<int, 2>* sp = springs_.data();
  const double *alpha = alpha_.data(), *beta = beta_.data(), *gamma = gamma_.data();
  double *a = a_.data(), *kp = kp_.data(), *u0 = u0_.data();
  const std::size_t n_s = springs_.size();
  for (std::size_t s = 0; s < n_s; ++s) {
    const double as = 0.5 * (h[sp[s][0]] + h[sp[s][1]]) * alpha[s];
    a[s] = as;
    kp[s] = as * beta[s];
    u0[s] = as * gamma[s];
  }
}

void WlcPowSprings::spring_law(std::size_t s, double l, double& u, double& d1, double& d2) const {
  law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
}

double WlcPowSprings::energy(const Positions& x) const {
  double e = 0.0, u, d1, d2;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const double l = (x.col(springs_[s][0]) - x.col(springs_[s][1])).norm();
    law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
    e += u - u0_[s]; // energy relative to the spring's rest state
  }
  return e;
}

namespace {

/// The add_forces loop for POW exponent M (2 or 1; 0: any m through std::pow), in blocks of
/// `block` springs: (1) gather the bond vectors, (2) the force magnitude of every spring of the
/// block on contiguous arrays, branch free (the guard is a select), so that the compiler
/// vectorizes its square root and division (-fno-math-errno, dpd/CMakeLists.txt), (3) scatter.
/// One square root and one division per spring: 1/l and 1/(1-x) from q = 1/(l (1-x_c)),
/// x_c = min(x, x_g) (beyond the guard 1/l = (1-x_g) q, within round-off of 1/l).
template <int M>
MESOWALL_SIMD_BODY void wlc_pow_forces_body(std::size_t n_s, const std::array<int, 2>* sp,
                                            const double* inv_lmax, const double* a,
                                            const double* kp, double m, const double* x,
                                            double* f) {
  constexpr double xg = WlcPowSprings::guard_x();
  constexpr std::size_t block = 256;
  const double dwg = dw_of(xg);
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
      const double xr = l * ilm[k];
      const double xc = std::min(xr, xg);
      const double q = 1.0 / (l * (1.0 - xc)); // 1/(l (1-x_c))
      const double il = (1.0 - xc) * q;        // 1/l
      const double om = l * q;                 // 1/(1-x_c)
      // w(x_c) + w'(x_g) (x - x_c): w(x) up to x_g (the second part is exactly 0), its linear
      // continuation beyond; no select to if-convert
      double d1 = ab[k] * ((0.25 * om * om - 0.25 + xc) + dwg * (xr - xc));
      if constexpr (M == 2)
        d1 -= kpb[k] * il * il;
      else if constexpr (M == 1)
        d1 -= kpb[k] * il;
      else
        d1 -= kpb[k] * std::pow(l, -m);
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

void WlcPowSprings::add_forces(const Positions& x, Positions& f) const {
  const std::size_t n_s = springs_.size();
  if (m_ == 2.0)
    wlc_pow_forces<2>(n_s, springs_.data(), inv_lmax_.data(), a_.data(), kp_.data(), m_, x.data(),
                      f.data());
  else if (m_ == 1.0)
    wlc_pow_forces<1>(n_s, springs_.data(), inv_lmax_.data(), a_.data(), kp_.data(), m_, x.data(),
                      f.data());
  else
    wlc_pow_forces<0>(n_s, springs_.data(), inv_lmax_.data(), a_.data(), kp_.data(), m_, x.data(),
                      f.data());
}

double WlcPowSprings::stiffness_bound(const Positions& x) const {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  double u, d1, d2;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const int i = springs_[s][0], j = springs_[s][1];
    const double l = (x.col(i) - x.col(j)).norm();
    law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
    const double k = std::max(std::abs(d2), std::abs(d1) / l);
    scratch_[static_cast<std::size_t>(i)] += k;
    scratch_[static_cast<std::size_t>(j)] += k;
  }
  return scratch_.empty() ? 0.0 : *std::max_element(scratch_.begin(), scratch_.end());
}

void WlcPowSprings::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 36 * springs_.size());
  double u, d1, d2;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const int i = springs_[s][0], j = springs_[s][1];
    const Vector3d d = x.col(i) - x.col(j);
    const double l = d.norm();
    law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
    terms::push_pair_hessian(hessian, i, j, d / l, d2, d1 / l);
  }
}

void WlcPowSprings::add_virial(const Positions& x, const Eigen::VectorXd& weight,
                               Eigen::Matrix3d& virial) const {
  double u, d1, d2;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const int i = springs_[s][0], j = springs_[s][1];
    const Vector3d d = x.col(i) - x.col(j);
    const double l = d.norm();
    law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
    virial -= (0.5 * (weight[i] + weight[j]) * d1 / l) * d * d.transpose();
  }
}

void WlcPowSprings::for_each_element_virial(const Positions& x,
                                            const ElementVirialSink& sink) const {
  double u, d1, d2;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const Vector3d d = x.col(springs_[s][0]) - x.col(springs_[s][1]);
    const double l = d.norm();
    law(l, lmax_[s], a_[s], kp_[s], m_, u, d1, d2);
    sink(springs_[s].data(), 2, (-d1 / l) * d * d.transpose());
  }
}

std::optional<std::string> WlcPowSprings::check(const Positions& x) const {
  std::size_t n_bad = 0, worst_s = 0;
  double worst = 0.0;
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const double l = (x.col(springs_[s][0]) - x.col(springs_[s][1])).norm();
    const double xr = l / lmax_[s];
    if (!std::isfinite(xr) || xr >= guard_x() || !(l > 0.0)) {
      if (n_bad == 0 || !(xr <= worst)) {
        worst_s = s;
        worst = xr;
      }
      ++n_bad;
    }
  }
  if (n_bad == 0)
    return std::nullopt;
  std::ostringstream o;
  o << "wlc_pow_springs: " << n_bad << " spring(s) at x = l/l_max >= " << guard_x()
    << " (linear continuation of the WLC force active) or degenerate; worst spring " << worst_s
    << " (particles " << springs_[worst_s][0] << ", " << springs_[worst_s][1]
    << ") at x = " << worst << ", l/l0 = " << worst * ratio_;
  return o.str();
}

} // namespace mesowall::dpd
