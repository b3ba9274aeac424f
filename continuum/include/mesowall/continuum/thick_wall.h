#pragma once
/// @file thick_wall.h
/// @brief Exact axisymmetric, incompressible thick-wall tube (conventions §4.2): pressure and axial
/// force by Gauss-Legendre quadrature through the wall, inverted for the inner radius; open ends,
/// prescribed axial stretch, prescribed closed-vessel axial force. The FE must converge to it.

#include "mesowall/common/table.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/membrane.h"

#include <vector>

namespace mesowall::continuum {

/// Gauss-Legendre nodes and weights on [-1, 1] (n ≥ 1), exact for polynomials of degree 2n − 1.
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

/// Thick-walled tube of reference mid radius R and thickness H (R_in = R − H/2,
/// R_out = R + H/2) made of a GohMaterial with fibre directions in (e_r, e_θ, e_z).
///
/// Deformation \f$ r^2 = r_{in}^2 + (\rho^2 - R_{in}^2)/\lambda_z \f$, \f$\lambda_\theta =
/// r/\rho\f$, \f$\lambda_r = 1/(\lambda_\theta\lambda_z)\f$; \f[ P = \int_{r_{in}}^{r_{out}}
/// (\hat\sigma_{\theta\theta} - \hat\sigma_{rr}) \frac{dr}{r},
///     \qquad f = \pi \int_{r_{in}}^{r_{out}} (2\hat\sigma_{zz} - \hat\sigma_{\theta\theta} -
///     \hat\sigma_{rr})\, r\, dr, \f]
/// integrated in the reference radius ρ (dr = ρ dρ / (λz r)) with n_points Gauss-Legendre points.
/// f is the applied axial force of a closed vessel; the wall's resultant is f + π r_in² P.
/// Reported λθ = r_mid / R with r_mid = (r_in + r_out)/2, h = r_out − r_in.
class ThickWallTube {
 public:
  /// Throws std::invalid_argument for R ≤ 0, H ≤ 0, H ≥ 2R or n_points < 1.
  ThickWallTube(GohMaterial material, double R, double H, int n_points = 24);

  /// State at inner radius r_in and axial stretch λz, with the pressure P and the axial forces
  /// that it requires (no solve).
  TubeState state(double r_in, double lambda_z) const;

  /// Open ends: wall resultant f + π r_in² P = 0 at pressure P (kPa).
  TubeState solve_open(double P, const TubeState* guess = nullptr) const;
  /// Prescribed axial stretch λz at pressure P.
  TubeState solve_stretch(double lambda_z, double P, const TubeState* guess = nullptr) const;
  /// Prescribed closed-vessel applied axial force f (mN) at pressure P.
  TubeState solve_force(double f_closed, double P, const TubeState* guess = nullptr) const;
  /// Prescribed wall resultant N = f + π r_in² P (open tube with end-ring force N) at P.
  TubeState solve_wall_force(double N, double P, const TubeState* guess = nullptr) const;

  /// Pressure sweep, columns as continuum::sweep_tube_pressure (open ends if lambda_z <= 0).
  Table sweep_pressure(const std::vector<double>& pressures, double lambda_z = 0.0,
                       bool closed_vessel_force = false) const;
  /// Axial-force sweep at fixed P, columns as continuum::sweep_tube_axial_force.
  Table sweep_axial_force(double P, const std::vector<double>& forces,
                          bool closed_vessel_force = true) const;

  double R() const { return R_; }                                  ///< reference mid radius
  double H() const { return H_; }                                  ///< reference thickness
  int n_points() const { return static_cast<int>(nodes_.size()); } ///< quadrature points

 private:
  /// r_in at axial stretch λz that balances pressure P.
  double inner_radius(double lambda_z, double P, double r_in_guess, int* n_eval) const;
  /// λz with target(state(r_in(λz), λz)) = value.
  TubeState solve_axial(double P, double (*quantity)(const TubeState&), double value,
                        const TubeState* guess, const char* what) const;

  GohMaterial material_;
  double R_, H_, R_in_, R_out_;
  std::vector<double> nodes_, weights_; ///< mapped to [R_in, R_out]
};

} // namespace mesowall::continuum
