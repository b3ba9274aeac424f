#pragma once
/// @file wlc_pow_springs.h
/// @brief The paper's matrix springs: WLC + POW (eqs. 2.7-2.9), stress-free rest lengths.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/terms/pair_bond_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// One spring per topology.matrix_edges entry, \f$ l_{max} = r\,l_0 \f$, \f$ x = l/l_{max} \f$,
/// \f$ x_0 = 1/r \f$ (r = l_max_ratio), \f$ a = k_BT/p \f$:
/// \f[ U_{WLC} = \frac{a\, l_{max}}{4}\frac{3x^2 - 2x^3}{1-x} \quad (2.7),\qquad
///     U_{POW} = \frac{k_p}{(m-1)l^{m-1}}\ (m \ne 1),\quad -k_p \ln l\ (m = 1) \quad (2.8), \f]
/// \f$ \partial_l U = a\,w(x) - k_p/l^m \f$, \f$ w(x) = \frac{1}{4(1-x)^2} - \frac14 + x \f$.
/// Zero force at each spring's own l0 gives \f$ k_p = a\,w(x_0)\,l_0^m \f$, and eq. 2.9,
/// \f[ h\mu_0 = \frac{\sqrt3\,a}{4 l_{max} x_0}\Big(\frac{x_0}{2(1-x_0)^3} - \frac{1}{4(1-x_0)^2}
///     + \frac14\Big) + \frac{\sqrt3 k_p (m+1)}{4 l_0^{m+1}}, \f]
/// gives a; h = mean thickness of the two end particles (Particles::thickness), recomputed by
/// update_coefficients() and frozen in between (initially from the mesh's h0).
/// A spring on a free boundary (an edge of one triangle only) represents half the lattice area
/// of an interior spring and gets half its a and k_p (area_share() 0.5; conventions §3 stress-free
/// springs are unaffected: zero force at l0). Without it the boundary springs carried twice the
/// modulus of their area: the end rings of the table-1 tube were pulled in and the pressure on
/// the tapered ends put up to 84 mN of axial force into the open tube (docs/dpd-quasi-static.md).
///
/// Guard x -> 1: for \f$ x > x_g = 1 - \epsilon \f$ (guard_x(), 0.99) the WLC force is continued
/// linearly (energy quadratically, C2 at x_g), so forces stay finite for any length; check()
/// reports every spring with x >= x_g (where the continuation replaces eq. 2.7).
class WlcPowSprings;

/// The WLC + POW law of WlcPowSprings (PairBondTerm's Law): per spring l_max, 1/l_max and the
/// frozen a = kBT/p, k_p and energy offset u0 (the energy at l0).
struct WlcPowLaw {
  static constexpr bool blocked_forces = true;
  std::vector<double> lmax, inv_lmax, a, kp, u0;
  double m = 2.0;     ///< POW exponent
  double ratio = 5.0; ///< l_max / l0

  PairLawValue at_length(std::size_t s, double l) const;
  double stiffness(std::size_t s, double l) const;
  std::optional<double> violation(std::size_t s, double l) const;
  std::string describe(std::size_t n_bad, std::size_t s, const std::array<int, 2>& pair,
                       double severity, double l) const;
  /// The blocked, vectorised force loop (SSE2/AVX2 builds, simd.h) over the same law: springs
  /// s0 .. s0 + n - 1.
  void add_forces(const std::array<int, 2>* springs, std::size_t s0, std::size_t n,
                  const double* x, double* f) const;
};

extern template class PairBondTerm<WlcPowLaw>;

class WlcPowSprings : public PairBondTerm<WlcPowLaw> {
 public:
  /// x beyond which the WLC law is continued linearly and check() complains.
  static constexpr double guard_x() { return 0.99; }

  /// mu0 in kPa, l_max_ratio = l_max / l0 > 1, m > 0 (m == 1: logarithmic POW).
  WlcPowSprings(const WallMesh& mesh, double mu0, double l_max_ratio, double m);

  std::string name() const override { return "wlc_pow_springs"; }
  /// a = kBT/p and k_p of every spring from particles.thickness (eq. 2.9).
  void update_coefficients(const Particles& particles) override;

  /// Number of springs.
  std::size_t n_springs() const { return bonds_.size(); }
  /// Particles of spring s.
  const std::array<int, 2>& spring(std::size_t s) const { return bonds_[s]; }
  /// Rest length l0 of spring s (mm).
  double rest_length(std::size_t s) const { return l0_[s]; }
  /// Area share of spring s: 1 inside, 0.5 on a free boundary (one adjacent triangle).
  double area_share(std::size_t s) const { return share_[s]; }
  /// Frozen kBT/p of spring s (mN).
  double kbt_over_p(std::size_t s) const { return law_.a[s]; }
  /// Frozen k_p of spring s (mN mm^m).
  double k_p(std::size_t s) const { return law_.kp[s]; }
  /// Energy, dU/dl and d2U/dl2 of spring s at length l (frozen coefficients).
  void spring_law(std::size_t s, double l, double& u, double& d1, double& d2) const;

 private:
  void set_coefficients(std::size_t s, double h);
  std::vector<double> l0_;
  /// Per spring, constant: a = h alpha, k_p = a beta, u0 = a gamma (eq. 2.9 is linear in h).
  std::vector<double> alpha_, beta_, gamma_;
  std::vector<double> share_; ///< area share (1 inside, 0.5 on a free boundary)
  double mu0_;
  std::size_t n_particles_ = 0;
};

} // namespace mesowall::dpd
