#pragma once
/// @file run.h
/// @brief Quasi-static run of a SceneConfig along its load path: DpdRun (conventions §6 table).

#include <mesowall/common/table.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/constraints.h>
#include <mesowall/dpd/solvers/load_stepping.h>

#include <memory>
#include <string>
#include <vector>

namespace mesowall::dpd {

class LinearStrategy;

/// Options of run_quasi_static beyond the SceneConfig.
struct RunOptions {
  std::string vtk_directory;    ///< if not empty: particles_NNNN.vtu, bonds_NNNN.vtp, *.pvd
  bool verbose = false;         ///< progress lines on stderr (also if config.solver.verbose)
  int max_cuts = 8;             ///< load-step cutting: smallest increment 2^-max_cuts
  bool throw_on_failure = true; ///< false: return the converged rows, completed = false
  /// Tubes: a prescribed lambda_z is the middle-third stretch and a prescribed axial force is the
  /// wall force through the middle section (conventions §3 "Measurement"); the end-ring stretch /
  /// force is corrected (secant / fixed point) until they match. false: imposed at the end rings.
  bool match_middle_section = true;
  double stretch_tolerance = 1e-7; ///< on the middle-third lambda_z (absolute)
  double force_tolerance = 1e-7;   ///< on the section force, relative to max(|f|, mu0 H l0)
  int max_matching_iterations = 12;
  /// Load-step predictor: when the end loads of a step continue those of the last two converged
  /// steps along the same direction, the first guess is the linear extrapolation of the two last
  /// converged states (x_k + r (x_k - x_{k-1}), r the ratio of the load increments) instead of
  /// x_k. It is used only if its relative force residual under the new loads is below that of x_k;
  /// a step that fails from it is redone from x_k. The converged states satisfy the same tolerance.
  bool predictor = true;
  /// Newton's linear strategy in place of the one config.solver.linear_solver names (a
  /// preconditioner from a library dpd does not link: bench/study_newton_linear); null: that one.
  std::shared_ptr<LinearStrategy> linear_strategy;
};

/// Result of a quasi-static run.
struct DpdRun {
  /// Tube: P_kPa (or F_mN first when only the axial force varies), lambda_theta, lambda_z,
  /// outer_diameter_mm, r_in_mm, thickness_mm, axial_force_mN (wall force through the middle
  /// section), axial_force_closed_mN (= axial_force_mN - pi r_in^2 P), end_axial_force_mN (end-ring
  /// reaction or applied force), end_stretch (applied end-to-end stretch, NaN if free),
  /// iterations, residual. Sheet: F_mN, lambda_x, lambda_y, thickness_mm, iterations, residual.
  /// One row per converged load step.
  Table table;
  double wall_seconds = 0.0;
  long n_particles = 0;
  int n_matrix_particles = 0, n_fibre_particles = 0;
  std::vector<int> iterations_per_step; ///< summed over sub-steps of each load step
  std::vector<int> cuts_per_step;       ///< failed attempts that were cut
  std::vector<int> matching_per_step;   ///< end-load corrections (match_middle_section)
  std::string method;                   ///< "newton" or "fire"
  std::string terms;                    ///< term list
  /// Largest fibre-matrix binding distance (mm) over the converged steps, the slip of the fibre
  /// particles against the matrix their bindings tie them to (0 without bindings). Small against
  /// the lattice edge when the binding does what it stands for (the fibres follow the matrix).
  double max_binding_slip = 0.0;
  /// The binding stiffness k_mf at the end of the run (mN/mm; 0 without bindings): the case's
  /// value, or the default raised wherever a step slid beyond FibreConfig::binding_slip_target.
  double binding_stiffness = 0.0;
  int n_binding_raises = 0; ///< load steps solved again with a stiffer binding
  bool completed = false;   ///< every load step converged
  std::string failure;      ///< message of the failed step (completed == false)
};

/// The rigid-body pins and planar constraint of a scene (no prescribed stretch): sheet: all z,
/// x and y of the matrix particle nearest the centre, x of the matrix particle with the same
/// reference x farthest from it in y; tube: z of every matrix particle of the middle ring, y of
/// the middle-ring particles nearest θ = 0 and θ = π, x of the one nearest θ = π/2.
void pin_rigid_modes(const Scene& scene, Constraints& constraints);

/// The LoadApplier of a scene built by build_scene (pressure, edge forces, axial force,
/// prescribed axial stretch of the end rings "z_min"/"z_max" about the middle ring).
LoadApplier make_load_applier(const Scene& scene);

/// Runs the load path of config.load_path quasi-statically (conventions §3 "Dynamics", §6).
DpdRun run_quasi_static(const SceneConfig& config, const RunOptions& options = {});

/// Same, on an existing scene (built by build_scene from scene.config).
DpdRun run_quasi_static(Scene& scene, const RunOptions& options = {});

} // namespace mesowall::dpd
