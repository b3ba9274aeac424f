#pragma once
/// @file fibre_springs.h
/// @brief Collagen fibre springs, eq. 2.11 / A9 (conventions §3 "Fibre springs"), tension only.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/terms/pair_bond_term.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// HGO fibre bonds of every family of topology.fibre_families (laws[i] for family i). Per bond
/// \f$ V_0 = d_{f0} l_0 h_0 \f$ (h0 the mean of the end particles' reference thickness) and
/// \f[ U = V_0 \frac{k_1}{2k_2}\big[e^{k_2 E^2} - 1\big],\quad E = \lambda^2 - 1,\quad
///     \lambda = l/l_0 \quad (U = 0 \text{ for } \lambda < 1). \f]
/// Then \f$ -\partial U/\partial l = -2k_1 V_0 E\lambda e^{k_2E^2}/l_0 \f$, whose magnitude
/// \f$ 2k_1 V_0 \lambda^2 E e^{k_2E^2}/l = 2 k_1 (d_f
/// h)\lambda^2(\lambda^2-1)e^{k_2(\lambda^2-1)^2} \f$ with \f$ d_f h = d_{f0} l_0 h_0 / l \f$ (eq.
/// A9) is exactly eq. 2.11 (attractive). The force is continuous at lambda = 1 (zero on both
/// sides); its derivative jumps.
///
/// Guard: with \f$ s = k_2E^2 \f$, for \f$ s > s_c \f$ (exponent_cap(), 300) \f$ e^s \f$ is
/// replaced by its second-order Taylor continuation \f$ e^{s_c}(1 + d + d^2/2) \f$, \f$ d = s -
/// s_c \f$: energy, force and Hessian stay finite and C1/C2-continuous (no inf/NaN even at fibre
/// stretch 1.5 with k2 = 524.6, s = 820), and check() reports every bond beyond the cap so a
/// solver can back off. The cap keeps forces below ~1e135 mN, so that squared norms of forces and
/// residuals (Eigen norm(), up to 1e308) cannot overflow either; for k2 = 524.6 it is fibre
/// stretch 1.325. k2 = 0 gives the limit \f$ V_0 k_1 E^2/2 \f$.
/// The HGO law of FibreSprings (PairBondTerm's Law): per bond l0, 1/l0, 1/l0^2, V0 k1 and k2.
struct FibreLawSet {
  static constexpr bool blocked_forces = false;
  std::vector<double> l0, inv_l0, inv_l0_sq, v0k1, k2;
  std::vector<int> family;

  PairLawValue at_length(std::size_t b, double l) const;
  bool force_over_length(std::size_t b, double rsq, double& c) const;
  double stiffness(std::size_t b, double l) const;
  std::optional<double> violation(std::size_t b, double l) const;
  std::string describe(std::size_t n_bad, std::size_t b, const std::array<int, 2>& pair,
                       double severity, double l) const;
};

extern template class PairBondTerm<FibreLawSet>;

/// The guarded HGO energy of one fibre as a function of its strain invariant E (FibreSprings: E =
/// lambda^2 - 1; DispersedFibreSprings: the GOH E): psi = V0 k1/(2 k2) [g(k2 E^2) - 1] and its
/// first two derivatives in E, with the exponent guard of FibreSprings; all zero for E <= 0 (the
/// tension switch).
void hgo_strain_law(double e, double v0k1, double k2, double& psi, double& d1, double& d2);

class FibreSprings : public PairBondTerm<FibreLawSet> {
 public:
  /// Exponent k2 E^2 above which e^s is continued polynomially (e^300 ~ 1.9e130).
  static constexpr double exponent_cap() { return 300.0; }

  /// Builds one spring per fibre bond; throws if laws.size() != number of families or d_f0 has
  /// the wrong size.
  FibreSprings(const WallMesh& mesh, std::vector<FibreLaw> laws);

  std::string name() const override { return "fibre_springs"; }

  /// Family index of bond b.
  int family(std::size_t b) const { return law_.family[b]; }
  /// Rest length of bond b (mm).
  double rest_length(std::size_t b) const { return law_.l0[b]; }
  /// Stretch l/l0 of bond b at x.
  double stretch(const Positions& x, std::size_t b) const;
  /// Tension dU/dl of bond b at x (mN, >= 0; 0 if slack), the magnitude of eq. 2.11.
  double tension(const Positions& x, std::size_t b) const;

  /// Energy phi, dphi/dl and d2phi/dl2 of one bond at length l (for tests and output).
  void bond_law(std::size_t b, double l, double& phi, double& d1, double& d2) const;
};

} // namespace mesowall::dpd
