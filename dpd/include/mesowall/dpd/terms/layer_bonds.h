#pragma once
/// @file layer_bonds.h
/// @brief Breakable harmonic bonds between the two layers of the peel scene (conventions §3
/// "Delamination", paper §2.4.2, table 4).

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/terms/pair_bond_term.h>
#include <mesowall/dpd/topology.h>

#include <cstdint>
#include <vector>

namespace mesowall::dpd {

/// Harmonic inter-layer bonds b = (i, j) with their own stiffness k_b, rest length L_b and
/// critical extension c_b:
/// \f[ U = \sum_{b\ \mathrm{intact}} \frac{k_b}{2} \big(|x_j - x_i| - L_b\big)^2 , \f]
/// the inter-layer analogue of eq. 2.2 with stiffness k_mm. A bond breaks irreversibly
/// (break_bonds) once its extension \f$ |x_j - x_i| - L_b \f$ exceeds c_b (l_crit); the energy it
/// held at that moment is recorded (broken_energy()), so that an energy audit can account for it.
/// Broken bonds contribute nothing: no force, no energy, no stiffness. Stiffness bound: largest
/// over particles of the sum of 2 k_b over its intact bonds (LayerBondLaw::stiffness).
/// The harmonic law of LayerBonds (PairBondTerm's Law): per bond k, L, and whether it is intact.
struct LayerBondLaw {
  static constexpr bool blocked_forces = false;
  std::vector<double> k, rest;
  std::vector<std::uint8_t> intact;

  PairLawValue at_length(std::size_t b, double l) const;
  bool force_over_length(std::size_t b, double rsq, double& c) const;
  /// 2 k_b for an intact bond: the pair Hessian [K -K; -K K] has the eigenvalues 2 eig(K), and
  /// K = k e e^T + k (1 - L/l)(I - e e^T) has k along the bond and k (1 - L/l) < k across it
  /// (negative when compressed: a physical buckling mode, not a limit of the explicit step).
  double stiffness(std::size_t b, double l) const;
  std::optional<double> violation(std::size_t b, double l) const;
  std::string describe(std::size_t n_bad, std::size_t b, const std::array<int, 2>& pair,
                       double severity, double l) const;
};

extern template class PairBondTerm<LayerBondLaw>;

class LayerBonds : public PairBondTerm<LayerBondLaw> {
 public:
  /// One bond per entry; all vectors of the same length (throws otherwise, or on k < 0, L < 0,
  /// l_crit <= 0).
  LayerBonds(std::vector<Bond> bonds, std::vector<double> rest_length, std::vector<double> k,
             std::vector<double> l_crit);

  std::string name() const override { return "layer_bonds"; }

  /// Breaks every intact bond whose extension at x exceeds its l_crit; records the step and the
  /// energy it held. Returns the number of bonds broken by this call.
  int break_bonds(const Positions& x, long step);

  /// Number of broken bonds.
  std::size_t n_broken() const { return n_broken_; }
  /// True while bond b is intact.
  bool intact(std::size_t b) const { return law_.intact[b] != 0; }
  /// Stiffness of bond b (mN/mm).
  double k(std::size_t b) const { return law_.k[b]; }
  /// Rest length of bond b (mm).
  double rest_length(std::size_t b) const { return law_.rest[b]; }
  /// Critical extension of bond b (mm).
  double l_crit(std::size_t b) const { return l_crit_[b]; }
  /// Extension |x_j - x_i| - L_b of bond b at x (mm), intact or not.
  double extension(const Positions& x, std::size_t b) const;
  /// Energy bond b held when it broke (mJ); 0 while intact.
  double broken_energy(std::size_t b) const { return broken_energy_[b]; }
  /// Step at which bond b broke; -1 while intact.
  long broken_step(std::size_t b) const { return broken_step_[b]; }
  /// Sum of broken_energy() over all bonds (mJ).
  double total_broken_energy() const { return total_broken_energy_; }
  /// Pairs of the intact bonds, in bond order (for the DPD pair forces).
  std::vector<Bond> intact_pairs() const;

 private:
  std::vector<double> l_crit_;
  std::vector<double> broken_energy_;
  std::vector<long> broken_step_;
  std::size_t n_broken_ = 0;
  double total_broken_energy_ = 0.0;
};

} // namespace mesowall::dpd
