#pragma once
/// @file membrane.h
/// @brief Thin-wall (membrane) references, conventions §4.1: a generic plane-stress MembraneLaw,
/// the incompressible GOH membrane, and robust solvers for the tube (open ends, prescribed axial
/// stretch, prescribed closed-vessel axial force) and the planar sheet with equal edge forces.

#include "mesowall/common/table.h"
#include "mesowall/continuum/material/goh_material.h"

#include <Eigen/Core>

#include <vector>

namespace mesowall::continuum {

/// In-plane response of a membrane under a homogeneous in-plane stretch (l1, l2) (principal,
/// no shear). Tubes: l1 = λθ, l2 = λz; sheets: l1 = λx, l2 = λy. A law may throw
/// std::overflow_error (or return +inf) for stretches beyond its range (fibre exponent, WLC
/// l_max): the solvers then treat that trial state as "past the root" and step back.
class MembraneLaw {
 public:
  virtual ~MembraneLaw() = default;
  /// Tensions (σ11 h, σ22 h): in-plane Cauchy stress times current thickness, mN/mm (plane
  /// stress: σ33 = 0).
  virtual Eigen::Vector2d tensions(double l1, double l2) const = 0;
  /// Current thickness h (mm).
  virtual double thickness(double l1, double l2) const = 0;
};

/// Incompressible plane-stress GOH membrane: λ3 = 1/(l1 l2), σ_ii = σ̂_ii − σ̂_33, h = H λ3.
class GohMembraneLaw : public MembraneLaw {
 public:
  /// Which principal frame the fibre directions of the material are given in.
  enum class Frame {
    tube, ///< (e_r, e_θ, e_z): l1 = λθ (index 1), l2 = λz (index 2), normal e_r (index 0)
    sheet ///< (x, y, z): l1 = λx (index 0), l2 = λy (index 1), normal z (index 2)
  };
  /// The law of `material` for a wall of reference thickness H (mm).
  GohMembraneLaw(GohMaterial material, double H, Frame frame);
  Eigen::Vector2d tensions(double l1, double l2) const override;
  double thickness(double l1, double l2) const override;
  /// The material.
  const GohMaterial& material() const { return material_; }

 private:
  /// Principal stretches (λ in the material's frame) of the membrane stretch (l1, l2).
  Eigen::Vector3d principal(double l1, double l2) const;
  GohMaterial material_;
  double H_;
  Frame frame_;
};

/// Equilibrium state of a pressurised tube (membrane or thick wall). Lengths in mm, forces mN.
struct TubeState {
  double pressure = 0.0;       ///< luminal pressure P (kPa)
  double lambda_theta = 1.0;   ///< r_mid / R
  double lambda_z = 1.0;       ///< axial stretch
  double r_mid = 0.0;          ///< current mid-wall radius
  double r_in = 0.0;           ///< current inner radius (r_mid − h/2)
  double r_out = 0.0;          ///< current outer radius (r_mid + h/2)
  double thickness = 0.0;      ///< current wall thickness h
  double outer_diameter = 0.0; ///< 2 r_out
  /// Axial resultant carried by the wall, 2π r_mid h σzz (membrane) or f + π r_in² P (thick
  /// wall): the end-ring force of an open tube (0 for open ends).
  double axial_force_wall = 0.0;
  /// Applied axial force of a closed vessel: axial_force_wall − π r_in² P (conventions §5).
  double axial_force_closed = 0.0;
  int n_evaluations = 0; ///< law / quadrature evaluations spent by the solver
};

/// Equilibrium of the planar sheet under equal total edge forces F.
struct SheetState {
  double force = 0.0;     ///< F (mN) on each edge
  double lambda_x = 1.0;  ///< stretch along x (width)
  double lambda_y = 1.0;  ///< stretch along y (length)
  double thickness = 0.0; ///< current thickness h (mm)
  double tension_x = 0.0; ///< σxx h (mN/mm)
  double tension_y = 0.0; ///< σyy h (mN/mm)
  int n_evaluations = 0;  ///< law evaluations spent by the solver
};

/// The membrane tube state at (λθ, λz) with the pressure that balances the hoop tension,
/// P = σθθ h / r_in (no solve; used by the solvers and tests).
TubeState membrane_tube_state(const MembraneLaw& law, double R, double lambda_theta,
                              double lambda_z);

/// Open ends: σθθ h = P r_in (r_in = r_mid − h/2, r_mid = R λθ) and σzz = 0. R is the reference
/// mid-surface radius (mm), P in kPa. `guess` (optional) warm-starts the search; without it the
/// solver walks from the stress-free state and returns the first equilibrium it meets.
/// H is the reference thickness (the law gives the current one; H is used only to check it).
TubeState solve_tube_open(const MembraneLaw& law, double R, double H, double P,
                          const TubeState* guess = nullptr);

/// Prescribed axial stretch: the hoop equation for λθ; axial forces out.
TubeState solve_tube_stretch(const MembraneLaw& law, double R, double H, double lambda_z, double P,
                             const TubeState* guess = nullptr);

/// Prescribed applied axial force of a closed vessel f: 2π r_mid h σzz = f + π r_in² P, with the
/// hoop equation. (For an open tube with end-ring force N, pass f = N − π r_in² P — or use
/// solve_tube_wall_force.)
TubeState solve_tube_force(const MembraneLaw& law, double R, double H, double f_closed, double P,
                           const TubeState* guess = nullptr);

/// Prescribed wall axial resultant N = 2π r_mid h σzz (open tube with end-ring force N).
TubeState solve_tube_wall_force(const MembraneLaw& law, double R, double H, double N, double P,
                                const TubeState* guess = nullptr);

/// Sheet Lx × Ly (x width, y length) of reference thickness H with total force x_share F on each
/// x edge and y_share F on each y edge: σxx h L_y λ_y = x_share F, σyy h L_x λ_x = y_share F.
SheetState solve_sheet(const MembraneLaw& law, double Lx, double Ly, double H, double F,
                       const SheetState* guess = nullptr, double x_share = 1.0,
                       double y_share = 1.0);

/// Column names of the tube tables (conventions §6), after the load column.
std::vector<std::string> tube_table_columns(const std::string& load_column);

/// One table row of a tube state: load, λθ, λz, outer diameter, axial force (closed-vessel f if
/// closed_vessel_force, else the wall resultant), r_in, thickness, r_out, both axial forces.
std::vector<double> tube_table_row(double load, const TubeState& s, bool closed_vessel_force);

/// Pressure sweep (column P_kPa): open ends if lambda_z <= 0, else at that axial stretch.
/// Columns: P_kPa, lambda_theta, lambda_z, outer_diameter_mm, axial_force_mN, r_in_mm,
/// thickness_mm, r_out_mm, axial_force_wall_mN, axial_force_closed_mN.
Table sweep_tube_pressure(const MembraneLaw& law, double R, double H,
                          const std::vector<double>& pressures, double lambda_z = 0.0,
                          bool closed_vessel_force = false);

/// Axial-force sweep at a fixed pressure (column F_mN, same columns as sweep_tube_pressure). The
/// forces are closed-vessel applied forces f if closed_vessel_force, else end-ring forces of an
/// open tube (wall resultants).
Table sweep_tube_axial_force(const MembraneLaw& law, double R, double H, double P,
                             const std::vector<double>& forces, bool closed_vessel_force = true);

/// Sheet force sweep. Columns: F_mN, lambda_x, lambda_y, thickness_mm.
Table sweep_sheet(const MembraneLaw& law, double Lx, double Ly, double H,
                  const std::vector<double>& forces, double x_share = 1.0, double y_share = 1.0);

} // namespace mesowall::continuum
