#pragma once
/// @file scene_builder.h
/// @brief build_scene(SceneConfig): mesh by geometry kind, then exactly the terms the config
/// enables (declared in scene.h), plus the helpers that decide which terms a config needs.

#include <mesowall/dpd/scene.h>

#include <memory>

namespace mesowall::dpd {

/// Which terms a config enables (the single decision used by build_scene).
struct TermSelection {
  bool neo_hookean = false;      ///< matrix model neo_hookean
  bool wlc_pow = false;          ///< matrix model wlc_pow
  bool area_constraint = false;  ///< wlc_pow with k_a != 0
  bool fibre_springs = false;    ///< layout != none
  bool binding = false;          ///< with fibres and k_mf > 0
  bool luminal_pressure = false; ///< tube with a non-zero pressure somewhere on the load path
  bool edge_forces = false;      ///< sheet edge loads / tube axial force on the load path
  bool matrix_bending = false;   ///< matrix.bending_stiffness > 0
  /// Resolved stiffness > 0. For the default (negative) stiffness build_scene adds the term only
  /// where the mesh has fibre particles between matrix nodes (fibres_between_matrix_nodes()).
  bool matrix_curvature_difference = false;
  double k_a = 0.0; ///< resolved (k_a < 0: mu0)
  /// Resolved stiffness of the matrix curvature-difference stabiliser (mN mm): the config's
  /// value, or for a negative value default_curvature_difference_stiffness().
  double curvature_difference_stiffness = 0.0;
  double k_mf = 0.0; ///< resolved (k_mf < 0: 1e4 mu0 H)
};

/// Ratio c of the default stabiliser stiffness D = c mu0 H l0^2 (default_curvature_difference_
/// stiffness()).
constexpr double curvature_difference_ratio = 250.0;

/// Default stiffness D of the matrix curvature-difference stabiliser (mN mm), sized from the
/// material and the mesh: D = c mu0 H l0^2 with c = curvature_difference_ratio and l0 the
/// requested level-0 matrix edge (geometry.l0, not divided by 2^refinement, so that every level of
/// a refinement study carries the same D and the term's contribution vanishes as O(l^2) where the
/// deformation is not homogeneous). Why this size: a matrix node between off-node fibre particles
/// that leaves the surface by w releases about N w^2 of membrane compression N ~ mu0 H lambda_3^2
/// and costs about D (w / l0)^2 per translated-edge pair, so D must exceed a few N l0^2; c = 250
/// leaves a margin of ~60 at lambda_3 = 2 (docs/dpd-engine.md). Zero without fibres (nothing to
/// stabilise against) and on sheets (in-plane loads keep the flat state an exact equilibrium by
/// symmetry, and the term's Hessian would multiply the sheet's Newton cost by ~6). build_scene
/// adds it at this default where fibre particles sit between matrix nodes
/// (fibres_between_matrix_nodes) or the fibres are dispersed (kappa > 0: a fibre with E > 0
/// pulls even when it is shorter than at rest, and the table-1 tube at kappa = 0.1 shortens to
/// lambda_z 0.62 at 2 kPa, compressing the matrix axially; without the term Newton stops there).
double default_curvature_difference_stiffness(const SceneConfig& config);

/// Resolves the term selection and default coefficients of a config.
TermSelection select_terms(const SceneConfig& config);

/// True when some fibre particle away from a tube's end planes is bound inside a matrix triangle
/// (largest barycentric weight below 1 - 1e-9) rather than on one of its vertices. Only then can
/// the matrix nodes between fibre particles wrinkle, so only then does build_scene add the
/// default stabiliser (a negative matrix.curvature_difference_stiffness): on a lattice whose
/// fibre particles sit on matrix nodes (the table-1 tube at alpha = 30 deg) it would add cost
/// (6x the Newton time there) and nothing else.
bool fibres_between_matrix_nodes(const WallMesh& mesh);

/// Fibre laws per family of a mesh, by family name: "diagonal*" -> config.diagonal,
/// "circumferential" -> config.circumferential, "axial" -> config.axial (throws otherwise).
std::vector<FibreLaw> fibre_laws(const WallMesh& mesh, const FibreConfig& config);

/// The fibre term of a mesh: FibreSprings (pure HGO) for config.kappa = 0, else
/// DispersedFibreSprings with the GOH dispersion config.kappa; laws from fibre_laws().
std::unique_ptr<ForceTerm> make_fibre_springs(const WallMesh& mesh, const FibreConfig& config);

/// Four-fibre tubes: halves d_f0 of the circumferential bonds that lie on an end ring (both
/// particles in "z_min" or both in "z_max"). An end row of the fibre lattice represents half a row
/// spacing of wall (its cell is cut by the end plane), so with the interior d_f0 = l0 cos(alpha)
/// it would carry twice the hoop stiffness of its area and pull the end rings inwards
/// (docs/dpd-quasi-static.md). Returns the number of bonds changed.
int halve_end_row_circumferential_cells(WallMesh& mesh);

} // namespace mesowall::dpd
