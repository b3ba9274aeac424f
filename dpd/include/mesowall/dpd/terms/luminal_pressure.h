#pragma once
/// @file luminal_pressure.h
/// @brief Luminal pressure as mid-surface face forces (conventions §3 "Loads").

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/terms/term_geometry.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// Face forces on the matrix triangles: each vertex of triangle t receives
/// \f[ f_i = \frac{P_{eff,t} A_t \hat n_t}{3} = \frac{P_{eff,t}}{6} (x_2-x_1)\times(x_3-x_1),
///     \qquad P_{eff,t} = P\,\frac{r_t - h_t/2}{r_t}, \f]
/// r_t the distance of the triangle centroid from the z axis and \f$ h_t = h_{t0}A_{t0}/A_t \f$,
/// both frozen in update_coefficients() (initially from the reference state), so that the hoop
/// balance is the thin-wall \f$ \sigma_{\theta\theta} h = P r_{in} \f$. A triangle with r_t <= 0
/// gets P_eff = P. The normal is the triangles' orientation (outward on a tube).
///
/// Energy: \f$ -\sum_t P_{eff,t} V_t \f$, \f$ V_t = \frac16 x_1\cdot(x_2\times x_3) \f$. It is the
/// exact work potential of the face forces for a closed surface with uniform P_eff; for an open
/// tube (or non-uniform P_eff) it is a diagnostic only (the follower load has no potential).
/// add_hessian() adds the symmetric part of the load stiffness -df/dx; add_full_tangent() all of
/// it, with the derivative of the frozen factor P_eff/P.
class LuminalPressure : public ForceTerm {
 public:
  /// pressure in kPa (= mN/mm^2).
  LuminalPressure(const WallMesh& mesh, double pressure_kPa);

  std::string name() const override { return "luminal_pressure"; }
  /// Freezes r_t and h_t from particles.x.
  void update_coefficients(const Particles& particles) override;
  /// The same with h_t from the scene's thickness pass (only the centroid radii are computed).
  void update_coefficients_with(const Particles& particles,
                                const Eigen::VectorXd& triangle_thickness) override;
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_full_tangent() const override { return true; }
  void add_full_tangent(const Positions& x, Triplets& tangent) const override;
  bool is_internal() const override { return false; }

  /// Sets the luminal pressure P (kPa).
  void set_pressure(double pressure_kPa) { p_ = pressure_kPa; }
  /// Current luminal pressure P (kPa).
  double pressure() const { return p_; }
  /// Frozen P_eff / P of triangle t.
  double ratio(std::size_t t) const { return ratio_[t]; }

 private:
  void freeze(const Positions& x);
  std::vector<std::array<int, 3>> tri_;
  std::vector<double> h0a0_;  ///< h_t0 A_t0 per triangle
  std::vector<double> ratio_; ///< (r_t - h_t/2)/r_t, frozen
  double p_;
  double bound_factor_ = 0.0; ///< max over particles of sum of incident |e|/12 (times |P|)
  mutable std::vector<double> scratch_;
  terms::PullIndex pull_;            ///< the three vertices of every triangle, ascending t
  /// add_forces's scratch, (P_eff/6) n_t per triangle: like scratch_, one term object is not
  /// for concurrent calls (every scene owns its terms)
  mutable std::vector<double> face_;
};

} // namespace mesowall::dpd
