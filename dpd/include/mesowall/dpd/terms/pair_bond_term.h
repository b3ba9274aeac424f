#pragma once
/// @file pair_bond_term.h
/// @brief A term of independent two-particle bonds written once: the law of one bond (energy and
/// its first two derivatives in the length) and one template that turns it into forces, Hessian,
/// virial (total and per bond), stiffness bound and domain checks (in the manner of HOOMD-blue's
/// bond evaluators driven by PotentialBond<evaluator>).

#include <mesowall/dpd/force_term.h>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// One bond's law at one length l: U, (dU/dl)/l and d2U/dl2, and whether the bond carries force
/// there (false: a slack tension-only fibre, a broken or collapsed bond; it then adds no force,
/// Hessian or virial, and u is its energy, usually 0).
struct PairLawValue {
  double u = 0.0;
  double d1_over_l = 0.0;
  double d2 = 0.0;
  bool engaged = false;
};

/// The bonds of a pair term under a law. A Law provides, for bond b (its own per-bond data):
/// - `PairLawValue at_length(std::size_t b, double l) const`: the law at length l;
/// - `bool force_over_length(std::size_t b, double rsq, double& c) const`: c = (dU/dl)/l from the
///   squared length (the force loop's entry: a law may skip the square root), false if the bond
///   carries no force;
/// - `double stiffness(std::size_t b, double l) const`: the bond's share of a particle's
///   stiffness bound (mN/mm);
/// - `std::optional<double> violation(std::size_t b, double l) const`: a severity (larger is
///   worse) if l is outside the law's domain, else nothing;
/// - `std::string describe(std::size_t n_bad, std::size_t b, const std::array<int, 2>& pair,
///   double severity, double l) const`: the check() message for n_bad violations of which bond b
///   (particles pair, length l) is the worst;
/// - `static constexpr bool blocked_forces`, and if true `void add_forces(const std::array<int,2>*
///   bonds, std::size_t b0, std::size_t n, const double* x, double* f) const`: a blocked,
///   vectorised force loop over bonds b0 .. b0 + n - 1, which must evaluate the same law (the
///   law's only copy is the function both call).
/// The law's length-form and squared-length-form must be one computation (one function called
/// by both), so that forces, energy and tangent cannot drift apart.
template <class Law>
class PairBondTerm : public ForceTerm {
 public:
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  /// K_b = U'' n n^T + (U'/l)(I - n n^T) as [[K, -K], [-K, K]] on (i, j), engaged bonds only.
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_virial() const override { return true; }
  /// Sum over engaged bonds of -w_b (U'/l) d d^T, d = x_i - x_j, w_b the mean weight of its ends.
  void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                  Eigen::Matrix3d& virial) const override;
  bool has_element_virials() const override { return true; }
  /// One element per engaged bond: sink(bond particles, 2, -(U'/l) d d^T), the bond's share of
  /// add_virial() with unit weights (per-particle wall stresses, io/vtk.h).
  void for_each_element_virial(const Positions& x, const ElementVirialSink& sink) const override;
  std::optional<std::string> check(const Positions& x) const override;
  /// Groups the bonds by the blocks of their two particles.
  bool partition(const BlockPartition& p) override;
  double energy_group(const Positions& x, std::size_t g) const override;
  void add_forces_group(const Positions& x, Positions& f, std::size_t g) const override;
  void add_hessian_group(const Positions& x, Triplets& hessian, std::size_t g) const override;

  /// Number of bonds.
  std::size_t n_bonds() const { return bonds_.size(); }
  /// Particle pair of bond b.
  const std::array<int, 2>& bond(std::size_t b) const { return bonds_[b]; }
  /// The law at length l of bond b (frozen coefficients).
  PairLawValue law_at(std::size_t b, double l) const { return law_.at_length(b, l); }

 protected:
  /// Sizes the per-particle scratch of the stiffness bound from the bonds (call once the bonds
  /// are set).
  void finish_bonds();

  std::vector<std::array<int, 2>> bonds_;
  Law law_;

 private:
  double energy_range(const Positions& x, std::size_t b0, std::size_t b1) const;
  void forces_range(const Positions& x, Positions& f, std::size_t b0, std::size_t b1) const;
  void hessian_range(const Positions& x, Triplets& hessian, std::size_t b0, std::size_t b1) const;

  mutable std::vector<double> scratch_;
  ElementGroups groups_;
};

} // namespace mesowall::dpd
