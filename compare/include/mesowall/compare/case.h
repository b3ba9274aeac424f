#pragma once
/// @file case.h
/// @brief compare::Case: everything one verification case needs (read from a cases/*.prm file by
/// case_parser.h), and its mappings to the DPD scene and the continuum inputs. Units of SPEC §1:
/// mm, kPa, mN; angles in degrees in the Case, radians only inside the continuum parameters.

#include "mesowall/continuum/material/goh_parameters.h"
#include "mesowall/dpd/scene_config.h"

#include <string>
#include <vector>

namespace mesowall::compare {

/// The models a case can compare (file names DIR/<case>/<model>.csv).
enum class Model { dpd, membrane, thickwall, fe, cauchy_born };

/// "dpd", "membrane", "thickwall", "fe", "cauchy_born".
std::string to_string(Model m);
/// Inverse of to_string(Model); throws std::invalid_argument for an unknown name.
Model model_from_string(const std::string& name);

/// 1 mmHg in kPa (SPEC §1).
constexpr double mmHg_in_kPa = 0.133322;

/// What is ramped along the load path (the first column of every output table).
enum class Protocol {
  pressure,    ///< tube: luminal pressure 0..max (open ends, or at a fixed axial stretch)
  axial_force, ///< tube: axial force applied on the open tube's end ring at a fixed pressure
  edge_force   ///< sheet: equal total force on each of the four edges
};

/// Geometry of the stress-free wall (subsection "geometry").
struct CaseGeometry {
  dpd::GeometryConfig::Kind kind = dpd::GeometryConfig::Kind::tube;
  double radius = 4.745;   ///< tube mid-surface radius R (mm)
  double length = 10.0;    ///< tube axial length / sheet length along y (mm)
  double width = 10.0;     ///< sheet width along x (mm)
  double thickness = 0.43; ///< H (mm)
};

/// GOH material shared by both sides (subsection "material").
struct CaseMaterial {
  dpd::FibreConfig::Layout layout = dpd::FibreConfig::Layout::two_fibre;
  double mu0 = 7.64;       ///< matrix shear modulus (kPa)
  double alpha_deg = 30.0; ///< diagonal fibre angle from the tube axis / sheet y axis (deg)
  dpd::FibreLaw diagonal{996.6, 524.6};
  dpd::FibreLaw circumferential; ///< four-fibre only
  dpd::FibreLaw axial;           ///< four-fibre only
  double kappa = 0.0;            ///< GOH dispersion (continuum only; DPD matches kappa = 0)
};

/// DPD model and solver (subsection "dpd").
struct CaseDpd {
  dpd::MatrixConfig::Model matrix_model = dpd::MatrixConfig::Model::neo_hookean;
  double l0 = 1.485;         ///< requested matrix edge length (mm)
  double fibre_l0 = 0.0;     ///< requested fibre diamond side (mm); <= 0: from the matrix l0
  /// tube: fibre end rows on the end planes (default) or at their lattice positions
  dpd::FibreConfig::EndRows fibre_end_rows = dpd::FibreConfig::EndRows::cut;
  int refinement = 0;        ///< each level halves l0
  double k_a = -1.0;         ///< kPa; negative: default k_a = mu0 (SPEC §3)
  double l_max_ratio = 5.0;  ///< l_max / l0 (wlc_pow)
  double pow_exponent = 2.0; ///< m of eq. 2.8 (wlc_pow)
  double k_mf = -1.0;        ///< mN/mm; negative: default 1e4 mu0 H
  double bending_stiffness = 0.0; ///< mN mm; stabilising matrix hinge bending (0: absent)
  /// mN mm; matrix wrinkling stabiliser (0: absent; negative: sized from mu0, H and l0)
  double curvature_difference_stiffness = -1.0;
  dpd::SolverConfig::Method method = dpd::SolverConfig::Method::newton;
  double force_tolerance = 1e-8;
  int max_iterations = 20000;
  int n_threads = 1;
};

/// Continuum references (subsection "continuum").
struct CaseContinuum {
  int thick_wall_points = 64;          ///< quadrature points through the wall (thick wall)
  int fe_refinement = 0;               ///< global refinements of the FE mesh
  int fe_degree = 2;                   ///< FE polynomial degree
  double fe_bulk_ratio = 1e5;          ///< K / mu of the volumetric penalty (SPEC §2: >= 1000)
  int fe_n_axial_cells = 1;            ///< FE cells along the tube axis / sheet side
  int fe_n_radial_cells = 2;           ///< FE cells through the thickness
  int fe_n_circumferential_cells = 16; ///< FE cells around the (quarter or full) tube
};

/// Load path (subsection "loading").
struct CaseLoading {
  Protocol protocol = Protocol::pressure;
  bool pressure_in_mmHg = false;   ///< the case gave pressures in mmHg (output column P_mmHg)
  double max_load = 20.0;          ///< kPa (pressure) or mN (forces), already converted to kPa
  int n_steps = 10;                ///< load steps after the initial unloaded state
  double fixed_pressure_kPa = 0.0; ///< axial_force protocol: pressure held during the ramp
  double axial_stretch = 0.0;      ///< > 0: prescribed λz during the pressure ramp; 0: open ends
  int n_preload_steps = 4;         ///< steps ramping λz or the fixed pressure (not reported)
  bool closed_vessel_axial_force = false; ///< report f = f_open − π r_in² P (SPEC §5)
};

/// Acceptance tolerances of the comparison (subsection "comparison").
struct CaseComparison {
  std::string reference = "membrane"; ///< model the others are compared against
  double relative_tolerance = 0.02;   ///< max relative difference accepted (all quantities)
  double absolute_tolerance = 0.0;    ///< or an absolute one (0: unused)
};

/// One verification case (one .prm file).
struct Case {
  std::string name;        ///< case name (output folder DIR/<name>/)
  std::string file;        ///< the file it was read from ("" if built in code)
  std::string description; ///< free text
  CaseGeometry geometry;
  CaseMaterial material;
  CaseDpd dpd;
  CaseContinuum continuum;
  CaseLoading loading;
  CaseComparison comparison;
  std::vector<Model> models{Model::dpd, Model::membrane}; ///< models the case runs by default

  /// True for tube cases.
  bool is_tube() const { return geometry.kind == dpd::GeometryConfig::Kind::tube; }
  /// Name of the load column of every output table: "P_kPa", "P_mmHg" or "F_mN".
  std::string load_column() const;
  /// The reported loads (n_steps + 1 values from 0 to max_load, in kPa or mN).
  std::vector<double> loads() const;
  /// The load in the case's output unit (kPa -> mmHg for mmHg cases, else unchanged).
  double load_in_output_unit(double load) const;

  /// The DPD scene: geometry, matrix, fibres, solver, and the load path including the preload
  /// steps (the first loading.n_preload_steps steps when a stretch or pressure is held).
  dpd::SceneConfig to_scene_config() const;
  /// Number of leading load steps of to_scene_config().load_path that are preload (not reported).
  int n_preload_steps() const;

  /// GOH parameters of the continuum side (fibre directions in the tube's (e_r, e_θ, e_z) basis
  /// or the sheet's (x, y, z)); bulk_modulus = fe_bulk_ratio * mu0.
  continuum::GohParameters goh_parameters() const;
};

} // namespace mesowall::compare
