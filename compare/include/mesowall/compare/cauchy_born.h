#pragma once
/// @file cauchy_born.h
/// @brief The Cauchy-Born membrane of the DPD lattice (conventions §4.3): the in-plane stresses of
/// the periodic matrix+fibre lattice of a case under a homogeneous stretch, as a continuum
/// MembraneLaw, so that the membrane solvers of continuum/membrane.h can use it in place of the
/// GOH law.
///
/// How: the case's lattice is built as a small flat sheet patch by dpd::build_scene (the same
/// mesh generator and the same force terms as the particle run, so it cannot drift from them), its
/// reference positions are mapped affinely, x = F X, the scene's state is refreshed
/// (update_state(): thickness field, WLC/area coefficients from the homogeneous thickness), and the
/// internal terms' virial V = Σ_e w_e Σ_{i∈e} (x_i − c_e) ⊗ f_i^e (ForceTerm::add_virial) is taken
/// with particle weights w that select an interior window. The membrane stress (force per current
/// length) is N = −V / (det F · A_w).
///
/// The window is exact, not approximate: w(X) = g_x(X_x) g_y(X_y) with g a trapezoid of integral L
/// whose ramps are one lattice period wide. For any translate of a rectangular lattice of periods
/// (p_x, p_y) the lattice sum of such a w equals L_x L_y / (p_x p_y) independently of the offset
/// (the trapezoid is a box of width L convolved with a box of one period). Every element slot of
/// the triangular matrix lattice and of the diamond fibre lattice is such a translate, so
/// Σ_e w_e V_e = A_w × (virial per reference area) to rounding error, without any boundary layer.
/// The matrix terms and the fibre terms get their own weights (periods of their own lattices).

#include "mesowall/compare/case.h"
#include "mesowall/continuum/membrane.h"
#include "mesowall/dpd/scene.h"
#include "mesowall/dpd/scene_config.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::compare {

/// Size of the Cauchy-Born patch.
struct CauchyBornOptions {
  /// Window integral length in lattice periods (of the coarser of the two lattices) per
  /// direction; the patch is the window's support plus a margin of three lattice lengths.
  int window_periods = 2;
};

/// The Cauchy-Born membrane law of a case's DPD lattice (matrix model, fibre layout, parameters).
/// l1 is the stretch along x of the sheet = circumferential (θ) of a tube, l2 along y = axial (z).
/// Not thread-safe: tensions() reuses one cached patch.
class CauchyBornMembrane : public continuum::MembraneLaw {
 public:
  /// Builds the patch from the DPD side of a scene configuration (geometry kind, size and load
  /// path are replaced by the patch's; refinement is ignored: the law is scale-free).
  explicit CauchyBornMembrane(const dpd::SceneConfig& config,
                              const CauchyBornOptions& options = {});
  /// Same from a case (its to_scene_config()).
  explicit CauchyBornMembrane(const Case& c, const CauchyBornOptions& options = {});
  ~CauchyBornMembrane() override;

  /// Membrane tensions (σ11 h, σ22 h) in mN/mm under the stretch diag(l1, l2).
  Eigen::Vector2d tensions(double l1, double l2) const override;
  /// Current thickness H / (l1 l2) (incompressible, = the DPD triangle thickness h0 A0/A).
  double thickness(double l1, double l2) const override;

  /// Full in-plane membrane stress (force per current length, symmetric 2x2) under a general
  /// in-plane deformation gradient F (x, y components).
  Eigen::Matrix2d membrane_stress(const Eigen::Matrix2d& F) const;

  /// Particles of the patch.
  long n_particles() const;
  /// Reference area of the window (mm²).
  double window_area() const;
  /// Reference thickness H (mm).
  double reference_thickness() const { return h0_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double h0_ = 0.0;
};

/// The GOH membrane law of a case (its goh_parameters(), frame tube or sheet, thickness H).
continuum::GohMembraneLaw goh_membrane_law(const Case& c);

/// The membrane equations (conventions §4.1) of a case solved with any law along the case's load
/// path: open or fixed-λz pressure sweep, axial-force sweep at the case's fixed pressure, or the
/// sheet with equal edge forces. First column c.load_column() (P_kPa, P_mmHg or F_mN), then the
/// membrane sweep's columns (continuum/membrane.h), in the runner's output contract (exactly the
/// membrane.csv / cauchy_born.csv of `mesowall run`): axial-force loads are end-ring forces of the
/// open tube (as in the DPD run); the axial_force_mN column is the closed-vessel force when the
/// case asks for it (loading.closed_vessel_axial_force).
Table case_membrane_table(const Case& c, const continuum::MembraneLaw& law);

/// The quantities compared for a case, with whether each is normalised by its range (forces)
/// rather than by its value: tube (open) lambda_theta, lambda_z; tube at fixed λz lambda_theta,
/// outer_diameter_mm, axial_force_mN (range); axial-force sweep lambda_theta, lambda_z,
/// outer_diameter_mm; sheet lambda_x, lambda_y.
std::vector<std::pair<std::string, bool>> compared_quantities(const Case& c);

} // namespace mesowall::compare
