#pragma once
/// @file fe_problem.h
/// @brief Plain-struct interface of the deal.II FE reference (conventions §4.5): describe a
/// tube, a sheet or a Gmsh mesh, call solve_*(), get a Table (conventions §6) and run statistics.
///
/// Formulation: 3D total-Lagrangian finite strain, Q2 displacement with a discontinuous P1
/// projection of the volume ratio and pressure (the three-field Q2-DGP1-DGP1 element of Simo-
/// Taylor-Pister / deal.II step-44 with both extra fields condensed on the cell), volumetric
/// energy U(J̃) = K/4 (J̃² − 1 − 2 ln J̃). See docs/fe.md. This header deliberately includes no
/// deal.II header (only <mpi.h>): callers stay fast to compile.

#include "mesowall/common/table.h"
#include "mesowall/continuum/material/goh_parameters.h"

#include <mpi.h>

#include <string>
#include <vector>

namespace mesowall::continuum::fe {

/// Numerical options shared by every FE problem.
struct FeSolverOptions {
  int degree = 2;                     ///< displacement degree (1 or 2; 2 recommended)
  double bulk_modulus_ratio = 1e5;    ///< K/μ used if GohParameters::bulk_modulus is 0
  int max_newton_iterations = 30;     ///< per load (sub)step
  double residual_tolerance = 1e-10;  ///< ||R|| ≤ tol · (load scale) ends a step
  int n_substeps = 1;                 ///< equal substeps between consecutive output loads
  int max_step_cuts = 10;             ///< halvings of a failed substep before giving up (throws)
  std::string linear_solver = "auto"; ///< "direct" (MUMPS), "iterative" (GMRES + AMG), "auto"
  long max_direct_dofs = 150000;      ///< "auto" uses the direct solver up to this many DoFs
  std::string output_dir;             ///< if not empty: VTU/PVTU (+ .pvd) per output load there
  std::string output_name = "fe";     ///< file name stem of the VTU output
  bool verbose = false;               ///< Newton progress on rank 0 (stdout)
};

/// Axial condition of a tube segment (planar end sections in every mode).
enum class AxialMode {
  open,    ///< λz free, zero net axial force of the wall (open ends)
  stretch, ///< λz prescribed
  force    ///< closed vessel: applied axial force f given; wall resultant f + π r_in² P
};

/// What the load path of a tube sweeps.
enum class TubeSweep {
  pressure,   ///< loads are luminal pressures P (kPa), first column "P_kPa"
  axial_force ///< loads are applied closed-vessel forces f (mN) at fixed pressure, "F_mN"
};

/// Thick tube segment, reference mid-surface radius R, wall thickness H, luminal pressure as a
/// follower load on the inner surface. Modelled as a quarter ring (symmetry planes x = 0 and
/// y = 0) of axial length `length` with planar ends: u_z = 0 at z = 0 and u_z = (λz − 1) L
/// uniform at z = L (λz a global unknown for open / force modes). Mesh: n_radial × n_circ × 1
/// cells (the solution is homogeneous along z); `refinement` r gives n_radial = 2^r,
/// n_circ = 4 · 2^r unless n_radial / n_circumferential are set (> 0).
struct FeTubeProblem {
  GohParameters material; ///< fibre a0 in the local (e_r, e_θ, e_z) basis
  double R = 4.745;       ///< reference mid-surface radius, mm
  double H = 0.43;        ///< reference wall thickness, mm
  double length = 0.0;    ///< axial length of the modelled segment, mm (0: = H)
  AxialMode axial_mode = AxialMode::open;
  double lambda_z = 1.0;       ///< prescribed λz (stretch mode; also the initial state otherwise)
  double axial_force_mN = 0.0; ///< applied closed-vessel force f (force mode, pressure sweep)
  TubeSweep sweep = TubeSweep::pressure;
  std::vector<double> loads; ///< output load points (P in kPa or f in mN), from 0 upwards
  double pressure_kPa = 0.0; ///< fixed pressure of an axial-force sweep
  int refinement = 1;
  int n_radial = 0;
  int n_circumferential = 0;
  FeSolverOptions options;
};

/// Planar sheet Lx × Ly × H (reference), total edge forces x_share F on the x edges and y_share F
/// on the y edges (dead loads, uniform reference traction share F/(L H)), free faces. Modelled as one eighth (symmetry
/// planes x = 0, y = 0, z = 0): n_cells × n_cells × 1 cells.
struct FeSheetProblem {
  GohParameters material; ///< fibre a0 Cartesian (x, y, z)
  double Lx = 10.0, Ly = 10.0, H = 0.5;
  std::vector<double> forces_mN; ///< output loads F (total force on one edge), mN
  double x_share = 1.0, y_share = 1.0; ///< force on each x / y edge = share x F
  int n_cells = 2;
  FeSolverOptions options;
};

/// Any hexahedral mesh from a Gmsh .msh file (GridIn::read_msh), boundary ids = Gmsh physical
/// surface tags: `pressure_id` carries the luminal pressure (follower load, acting against the
/// outward normal), `fixed_id` is clamped (u = 0), `symmetry_x_id` / `_y_id` / `_z_id` have zero
/// normal displacement (planes normal to x / y / z). Ids that are absent are simply unused.
struct FeMeshProblem {
  GohParameters material; ///< a0 Cartesian, or local (e_r, e_θ, e_z) about the z axis
  bool cylindrical_fibres = false;
  /// Attach a CylindricalManifold about the z axis to every cell (tube meshes: refined cells and
  /// the MappingQ of the element then follow the exact circles instead of flat facets).
  bool cylindrical_manifold = false;
  std::string msh_file;
  std::vector<double> pressures_kPa;
  int pressure_id = 1;
  int fixed_id = 2;
  int symmetry_x_id = 3;
  int symmetry_y_id = 4;
  int symmetry_z_id = 5;
  int global_refinements = 0;
  FeSolverOptions options;
};

/// Result of an FE run (identical on every rank).
struct FeRun {
  /// Tube: P_kPa (or F_mN), lambda_theta ((r_in + r_out) / 2R, as the thick wall), lambda_z,
  /// outer_diameter_mm (2 r_out), r_in_mm, axial_force_mN (closed-vessel applied force f = N_wall −
  /// π r_in² P), wall_axial_force_mN (N_wall), thickness_mm, newton_iterations, step_seconds.
  /// Sheet: F_mN, lambda_x, lambda_y, thickness_mm, newton_iterations, step_seconds.
  /// Mesh: P_kPa, max_displacement_mm, newton_iterations, step_seconds.
  Table table;
  long n_dofs = 0;                    ///< displacement DoFs
  long n_cells = 0;                   ///< active cells
  int n_ranks = 1;                    ///< MPI ranks used
  std::vector<int> newton_iterations; ///< per output load (sum over its substeps)
  std::vector<double> step_seconds;   ///< wall time per output load
  int n_step_cuts = 0;                ///< substep halvings that were needed
  double wall_seconds = 0.0;          ///< total, including setup
  std::string linear_solver;          ///< what was used ("direct MUMPS", "GMRES+AMG")
};

/// Solves a tube load path. Throws std::runtime_error (step, load, reason) if a step fails
/// after max_step_cuts halvings. Collective over `comm`.
FeRun solve_tube(const FeTubeProblem& problem, MPI_Comm comm = MPI_COMM_WORLD);

/// Solves a sheet load path. Collective over `comm`.
FeRun solve_sheet(const FeSheetProblem& problem, MPI_Comm comm = MPI_COMM_WORLD);

/// Solves a pressure path on a Gmsh mesh. Collective over `comm`.
FeRun solve_mesh(const FeMeshProblem& problem, MPI_Comm comm = MPI_COMM_WORLD);

} // namespace mesowall::continuum::fe
