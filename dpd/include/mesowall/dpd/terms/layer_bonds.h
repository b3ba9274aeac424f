#pragma once
/// @file layer_bonds.h
/// @brief Breakable harmonic bonds between the two layers of the peel scene (conventions §3
/// "Delamination", paper §2.4.2, table 4).

#include <mesowall/dpd/force_term.h>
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
/// Broken bonds contribute nothing: no force, no energy, no stiffness.
class LayerBonds : public ForceTerm {
 public:
  /// One bond per entry; all vectors of the same length (throws otherwise, or on k < 0, L < 0,
  /// l_crit <= 0).
  LayerBonds(std::vector<Bond> bonds, std::vector<double> rest_length, std::vector<double> k,
             std::vector<double> l_crit);

  std::string name() const override { return "layer_bonds"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  /// Bound of the positive spectrum of the Hessian: largest over particles of the sum of 2 k_b
  /// over its intact bonds (the transverse curvature k_b (1 - L_b/l) never exceeds k_b; when
  /// negative it is a physical instability, not an explicit-step limit).
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_virial() const override { return true; }
  void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                  Eigen::Matrix3d& virial) const override;
  std::optional<std::string> check(const Positions& x) const override;

  /// Breaks every intact bond whose extension at x exceeds its l_crit; records the step and the
  /// energy it held. Returns the number of bonds broken by this call.
  int break_bonds(const Positions& x, long step);

  /// Number of bonds (intact and broken).
  std::size_t n_bonds() const { return bonds_.size(); }
  /// Number of broken bonds.
  std::size_t n_broken() const { return n_broken_; }
  /// Particle pair of bond b.
  const Bond& bond(std::size_t b) const { return bonds_[b]; }
  /// True while bond b is intact.
  bool intact(std::size_t b) const { return intact_[b] != 0; }
  /// Stiffness of bond b (mN/mm).
  double k(std::size_t b) const { return k_[b]; }
  /// Rest length of bond b (mm).
  double rest_length(std::size_t b) const { return rest_[b]; }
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
  std::vector<Bond> bonds_;
  std::vector<double> rest_, k_, l_crit_;
  std::vector<std::uint8_t> intact_;
  std::vector<double> broken_energy_;
  std::vector<long> broken_step_;
  std::size_t n_broken_ = 0;
  double total_broken_energy_ = 0.0;
};

} // namespace mesowall::dpd
