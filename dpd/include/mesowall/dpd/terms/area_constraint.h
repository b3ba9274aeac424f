#pragma once
/// @file area_constraint.h
/// @brief Per-triangle area constraint of the wlc_pow matrix, eq. 2.10.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// \f[ U_{area} = \sum_t \frac{k_a h_t (A_t - A_{0t})^2}{2 A_{0t}} \qquad (2.10) \f]
/// with \f$ h_t = h_{t0} A_{0t}/A_t \f$ the current triangle thickness, evaluated and frozen in
/// update_coefficients() (initially \f$ h_{t0} \f$), so that forces are exactly -grad U between
/// updates. k_a in kPa; the small-strain area modulus it adds is k_a h.
class AreaConstraint : public ForceTerm {
 public:
  /// Reference areas from mesh.X0, h_t from mesh.triangle_h0.
  AreaConstraint(const WallMesh& mesh, double k_a);

  std::string name() const override { return "area_constraint"; }
  /// h_t = h_t0 A_0t / A_t at particles.x.
  void update_coefficients(const Particles& particles) override;
  /// h_t from the scene's thickness pass (same value as update_coefficients() computes; a
  /// triangle with a non-finite h_t, i.e. zero or non-finite area, keeps h_t0 there too).
  void update_coefficients_with(const Particles& particles,
                                const Eigen::VectorXd& triangle_thickness) override;
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_virial() const override { return true; }
  void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                  Eigen::Matrix3d& virial) const override;
  bool has_element_virials() const override { return true; }
  void for_each_element_virial(const Positions& x, const ElementVirialSink& sink) const override;
  std::optional<std::string> check(const Positions& x) const override;
  /// Groups the triangles by the blocks of their vertices.
  bool partition(const BlockPartition& p) override;
  double energy_group(const Positions& x, std::size_t g) const override;
  void add_forces_group(const Positions& x, Positions& f, std::size_t g) const override;
  void add_hessian_group(const Positions& x, Triplets& hessian, std::size_t g) const override;

  /// Frozen thickness h_t of triangle t (mm).
  double thickness(std::size_t t) const { return h_[t]; }

 private:
  double energy_range(const Positions& x, std::size_t t0, std::size_t t1) const;
  void forces_range(const Positions& x, Positions& f, std::size_t t0, std::size_t t1) const;
  void hessian_range(const Positions& x, Triplets& hessian, std::size_t t0, std::size_t t1) const;

  ElementGroups groups_;
  std::vector<std::array<int, 3>> tri_;
  std::vector<double> a0_, h0_, h_; ///< reference area, reference and frozen thickness
  std::vector<double> h0a0_;        ///< h_t0 A_0t
  std::vector<double> c_;           ///< frozen k_a h_t / A_0t (the add_forces coefficient)
  double k_a_;
  mutable std::vector<double> scratch_;
};

} // namespace mesowall::dpd
