#pragma once
/// @file case.h
/// @brief compare::Case: everything one verification case needs (read from a cases/*.prm file by
/// case_parser.h), and its mappings to the DPD scene and the continuum inputs. Units: mm, kPa,
/// mN; angles in degrees in the Case, radians only inside the continuum parameters.

#include "mesowall/compare/parameters/patterns.h"
#include "mesowall/continuum/material/goh_parameters.h"
#include "mesowall/dpd/scene_config.h"

#include <array>
#include <string>
#include <vector>

namespace mesowall::compare {

/// The models a case can compare (file names DIR/<case>/<model>.csv).
enum class Model { dpd, membrane, thickwall, fe, cauchy_born };

/// "dpd", "membrane", "thickwall", "fe", "cauchy_born".
std::string to_string(Model m);
/// Inverse of to_string(Model); throws std::invalid_argument for an unknown name.
Model model_from_string(const std::string& name);

/// What is ramped along the load path (the first column of every output table).
enum class Protocol {
  pressure,    ///< tube: luminal pressure 0..max (open ends, or at a fixed axial stretch)
  axial_force, ///< tube: axial force applied on the open tube's end ring at a fixed pressure
  edge_force   ///< sheet: equal total force on each of the four edges
};

// The defaults of the fields below are their declared entries' defaults
// (parameters/case_parameters.cc); compare::Case() applies them.

/// Continuum references (subsection "continuum").
struct ContinuumConfig {
  int thick_wall_points{};          ///< quadrature points through the wall (thick wall)
  int fe_refinement{};              ///< global refinements of the FE mesh
  int fe_degree{};                  ///< FE polynomial degree
  double fe_bulk_ratio{};           ///< K / mu of the volumetric penalty; < 0: default
  int fe_n_axial_cells{};           ///< FE cells along the tube axis / sheet side
  int fe_n_radial_cells{};          ///< FE cells through the thickness
  int fe_n_circumferential_cells{}; ///< FE cells around the (quarter or full) tube
};

/// Load path (subsection "loading").
struct LoadingConfig {
  Protocol protocol{};
  bool pressure_in_mmHg{};          ///< the case gave pressures in mmHg (output column P_mmHg)
  double max_load{};                ///< kPa (pressure) or mN (forces), already converted to kPa
  std::string max_load_unit;        ///< the unit written after the max load ("": none)
  int n_steps{};                    ///< load steps after the initial unloaded state
  double fixed_pressure_kPa{};      ///< axial_force protocol: pressure held during the ramp
  std::string fixed_pressure_unit;  ///< the unit written after the fixed pressure ("": none)
  double axial_stretch{};           ///< > 0: prescribed λz during the pressure ramp; 0: open ends
  int n_preload_steps{};            ///< steps ramping λz or the fixed pressure (not reported)
  bool closed_vessel_axial_force{}; ///< report f = f_open − π r_in² P
  double x_edge_share{};            ///< edge_force: force on each x edge = share × load
  double y_edge_share{};            ///< edge_force: force on each y edge = share × load
};

/// Acceptance tolerances of the comparison (subsection "comparison").
struct ComparisonConfig {
  std::string reference;       ///< model the others are compared against
  double relative_tolerance{}; ///< max relative difference accepted (all quantities)
  double absolute_tolerance{}; ///< or an absolute one (0: unused)
};

/// One verification case (one .prm file): the configuration structs of both sides, each read
/// through its declared entries (parameters/case_parameters.h). The wall's material lives in the
/// DPD structs the continuum side reads as well: mu0 in `matrix`, the fibre layout, angle, laws
/// and dispersion in `fibres`.
struct Case {
  std::string name;        ///< case name (output folder DIR/<name>/)
  std::string file;        ///< the file it was read from ("" if built in code)
  std::string description; ///< free text
  std::vector<Model> models{Model::dpd, Model::membrane}; ///< models the case runs by default
  dpd::GeometryConfig geometry; ///< the wall, and the DPD mesh size (l0, refinement)
  dpd::MatrixConfig matrix;     ///< mu0 (both sides) and the DPD matrix network
  dpd::FibreConfig fibres;      ///< the collagen families (both sides) and their DPD lattice
  dpd::SolverConfig solver;     ///< the DPD equilibrium solver
  ContinuumConfig continuum;
  LoadingConfig loading;
  ComparisonConfig comparison;

  /// Every entry at its declared default (name "", models dpd and membrane).
  Case();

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

  /// The sheet's in-plane size (width along x, length along y, mm) as the DPD lattice builds it:
  /// whole equilateral cells, so the requested width and length rounded to the lattice
  /// (docs/meshes.md "Sheet"; a refinement study keeps the level-0 size). Every reference solves
  /// this sheet, so that the models compare the same problem. Sheets only.
  std::array<double, 2> sheet_size() const;

  /// K / mu0 of the FE's volumetric penalty: the case's `fe bulk ratio`, or by default
  /// 1e3 sigma / mu0 clamped to [1e5, 1e8], sigma the wall's nominal stress at the last load
  /// (nominal_wall_stress()): the FE's volumetric strain, and so its error against the
  /// incompressible references, scales as sigma / K (docs/fe.md "Compressibility").
  double fe_bulk_ratio() const;
  /// The largest nominal stress of the wall along the load path, kPa: P R / H (tube pressure,
  /// and the fixed pressure of the axial-force protocol), N / (2 pi R H) (end-ring force), the
  /// incompressible uniaxial stress of a prescribed axial stretch, or share F / (L H) (sheet
  /// edges, the shorter side).
  double nominal_wall_stress() const;

  /// GOH parameters of the continuum side (fibre directions in the tube's (e_r, e_θ, e_z) basis
  /// or the sheet's (x, y, z)); bulk_modulus = fe_bulk_ratio() * mu0.
  continuum::GohParameters goh_parameters() const;

 private:
  continuum::GohParameters goh_parameters_with_bulk(double bulk_modulus) const;
};

} // namespace mesowall::compare
