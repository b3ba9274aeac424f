#pragma once
/// @file scene_config.h
/// @brief Plain parameters of a DPD scene: what compare::Case fills from a .prm file and what
/// dpd::build_scene() turns into particles, topology and terms. Units of conventions §1.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// Elastin matrix (conventions §3).
struct MatrixConfig {
  enum class Model { wlc_pow, neo_hookean };
  Model model = Model::neo_hookean;
  double mu0 = 7.64;        ///< shear modulus (kPa)
  double k_a = -1.0;        ///< area-constraint coefficient (kPa); negative: default k_a = mu0
  double l_max_ratio = 5.0; ///< l_max / l0 of the WLC springs
  double pow_exponent = 2;  ///< m of eq. 2.8
  /// Stabilising hinge bending stiffness D of the matrix surface (mN mm; MatrixBending, not in
  /// the paper); 0: the term is absent.
  double bending_stiffness = 0.0;
  /// Stiffness D of the matrix curvature-difference stabiliser (mN mm;
  /// MatrixCurvatureDifference, not in the paper: no effect on homogeneous states); 0: absent;
  /// negative: sized from the material and the mesh (default_curvature_difference_stiffness()).
  double curvature_difference_stiffness = 0.0;
};

/// One collagen family's HGO parameters (eq. 2.11).
struct FibreLaw {
  double k1 = 0.0; ///< kPa
  double k2 = 0.0; ///< dimensionless
};

/// Collagen lattice (conventions §3 "Fibre springs", "Meshes").
struct FibreConfig {
  enum class Layout { none, two_fibre, four_fibre };
  Layout layout = Layout::two_fibre;
  double alpha_deg = 30.0;  ///< from the tube axis / from the sheet's y axis
  double l0 = 0.0;          ///< requested diamond side (mm); <= 0: from the matrix l0
  FibreLaw diagonal;        ///< the ±α families
  FibreLaw circumferential; ///< four-fibre only (x direction on a sheet)
  FibreLaw axial;           ///< four-fibre only (y direction on a sheet)
  double k_mf = -1.0;       ///< binding stiffness (mN/mm); negative: default 1e4 mu0 H
  /// With the default k_mf: the largest binding distance a quasi-static load step may end with,
  /// as a fraction of the lattice edge l0 / 2^r. A converged step beyond it raises k_mf in
  /// proportion and is solved again (docs/dpd-engine.md "Binding slip"); <= 0: k_mf stays fixed.
  double binding_slip_target = 0.01;
  /// GOH dispersion κ of every family (κ > 0: DispersedFibreSprings).
  double kappa = 0.0;
  /// Tube only: where the first and last fibre rows go when whole diamond rows do not fit the
  /// tube length. on_end_planes: moved axially onto the end planes (the end groups hold fibre
  /// particles, needed for a prescribed stretch or axial force; the end-row bonds change angle);
  /// lattice: every row at its lattice position, as many whole row spacings as fit inside the
  /// tube, centred (all bonds exact; the end strips of the matrix carry no fibre); cut: the
  /// lattice rows, and every fibre continued from the last row to the end plane, where it ends in
  /// a fibre particle of its own (a partial bond of the same direction and width: no matrix strip
  /// without fibres, no bond turned; docs/meshes.md).
  enum class EndRows { on_end_planes, lattice, cut };
  EndRows end_rows = EndRows::on_end_planes;
};

/// Geometry of the reference (stress-free) wall.
struct GeometryConfig {
  enum class Kind { tube, sheet };
  Kind kind = Kind::tube;
  double radius = 4.745;   ///< tube: mid-surface radius R (mm)
  double length = 10.0;    ///< tube: axial length (mm); sheet: length along y (mm)
  double width = 10.0;     ///< sheet: width along x (mm)
  double thickness = 0.43; ///< H (mm)
  double l0 = 1.485;       ///< requested matrix edge length (mm)
  int refinement = 0;      ///< each level halves l0 (about 4x the particles)
};

/// One quasi-static load step. NaN means "not imposed".
struct LoadStep {
  double pressure_kPa = 0.0;   ///< luminal pressure (tube)
  double edge_force_mN = 0.0;  ///< equal total force on each sheet edge (sheet)
  double axial_force_mN = 0.0; ///< total axial force applied on the tube end ring (open tube)
  double axial_stretch = std::numeric_limits<double>::quiet_NaN(); ///< prescribed λz (tube)
};

/// How equilibrium (or dynamics) is computed.
struct SolverConfig {
  enum class Method { newton, fire, verlet };
  /// Newton: the factorization of the tangent (solvers/sparse_direct.h). cholmod: supernodal
  /// Cholesky of its symmetric part (CHOLMOD, METIS) as GMRES's preconditioner, with the LU of
  /// umfpack where GMRES fails; umfpack: SuiteSparse UMFPACK LU, METIS ordering; eigen_lu: Eigen's
  /// SparseLU, COLAMD ordering.
  enum class LinearSolver { cholmod, umfpack, eigen_lu };
  Method method = Method::newton;
  LinearSolver linear_solver = LinearSolver::umfpack;
  double force_tolerance = 1e-8;  ///< relative force residual: max |f_i| / max |applied f_i|
  int max_iterations = 20000;     ///< per load step
  double dissipation_gamma = 0.0; ///< DPD dissipative coefficient (mN s/mm); 0: off
  double temperature_kBT = 0.0;   ///< DPD random-force energy (mJ); 0: off
  double time_step = 0.0;         ///< s; <= 0: chosen from the stiffest active term
  std::uint64_t seed = 1;         ///< random streams
  /// Threads of the run's parallel passes (run_with_threads); <= 0: the process-wide default
  /// (set_threads: MESOWALL_THREADS or every core). The results do not depend on it.
  int n_threads = 0;
  bool verbose = false; ///< progress lines on stderr
  /// Newton: short steps in a row before the stagnation shift (EquilibriumOptions); 0: never.
  int stagnation_steps = 2;
};

/// Everything needed to build and run one DPD scene.
struct SceneConfig {
  std::string name;
  GeometryConfig geometry;
  MatrixConfig matrix;
  FibreConfig fibres;
  SolverConfig solver;
  std::vector<LoadStep> load_path; ///< equilibrium is computed at each step in order
  /// Sheet: the total force on each x edge (x = 0, W) is edge_force_shares[0] x the step's
  /// edge_force_mN, on each y edge edge_force_shares[1] x it (planar biaxial protocols 1:1,
  /// 1:0.5, 0.5:1); equal shares on the particles of an edge either way.
  std::array<double, 2> edge_force_shares{1.0, 1.0};
};

} // namespace mesowall::dpd
