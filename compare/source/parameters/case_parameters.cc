/// @file case_parameters.cc
/// @brief The entries of a model case, declared once per configuration struct.

#include "mesowall/compare/parameters/case_parameters.h"

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>

namespace mesowall::compare::parameters {

namespace {

using Dim = QuantityPattern::Dimension;
namespace P = dealii::Patterns;
constexpr double inf = std::numeric_limits<double>::max();
const int max_int = P::Integer::max_int_value;

/// The models whose result depends on the DPD lattice (the particle run and the Cauchy-Born
/// membrane of the same lattice), on the particle run only, and on one continuum model.
const ModelSet lattice = models({Model::dpd, Model::cauchy_born});
const ModelSet particles = models({Model::dpd});
const ModelSet thick_wall = models({Model::thickwall});
const ModelSet fe = models({Model::fe});

/// A quantity that keeps the unit as written (the output columns follow it).
Entries::Field quantity_with_unit(double& x, std::string& unit, const QuantityPattern& p) {
  return Entries::Field{
      [&x, &unit] { return full_precision(x) + (unit.empty() ? "" : " " + unit); },
      [&x, &unit, p](const std::string& v) { x = p.convert(v, &unit); }};
}

/// The family entries k1, k2 of one collagen family in subsection `path`.
void family_entries(Entries& e, const std::string& path, dpd::FibreLaw& law, const std::string& k1,
                    const std::string& k2, const std::string& which) {
  e.section(path);
  e.quantity("k1", law.k1, QuantityPattern(Dim::pressure, 0, inf), k1, "HGO k1 of " + which);
  e.quantity("k2", law.k2, QuantityPattern(Dim::none, 0, inf), k2,
             "HGO k2 of " + which + " (dimensionless)");
}

} // namespace

void entries_of(Entries& e, dpd::GeometryConfig& g) {
  using K = dpd::GeometryConfig::Kind;
  e.section("geometry");
  e.selection<K>("kind", g.kind, {{"tube", K::tube}, {"sheet", K::sheet}}, "tube",
                 "tube or planar sheet (peel cases: peel, docs/delamination.md)");
  e.quantity("radius", g.radius, QuantityPattern(Dim::length, 0, inf, false), "4.745 mm",
             "tube mid-surface radius R of the stress-free wall");
  e.quantity("length", g.length, QuantityPattern(Dim::length, 0, inf, false), "10 mm",
             "tube axial length / sheet length along y");
  e.quantity("width", g.width, QuantityPattern(Dim::length, 0, inf, false), "10 mm",
             "sheet width along x");
  e.quantity("thickness", g.thickness, QuantityPattern(Dim::length, 0, inf, false), "0.43 mm",
             "wall thickness H");
  e.section("dpd", lattice);
  e.quantity("l0", g.l0, QuantityPattern(Dim::length, 0, inf, false), "1.485 mm",
             "requested matrix edge length");
  e.integer("refinement", g.refinement, 0, 6, "0", "each level halves l0 (about 4x the particles)");
}

void entries_of(Entries& e, dpd::MatrixConfig& m, const MatrixPlacement& where) {
  using M = dpd::MatrixConfig::Model;
  e.section(where.material);
  e.quantity("mu0", m.mu0, QuantityPattern(Dim::pressure, 0, inf, false), "7.64 kPa",
             "matrix shear modulus");
  e.section(where.network, lattice);
  e.selection<M>("matrix model", m.model,
                 {{"neo_hookean", M::neo_hookean}, {"wlc_pow", M::wlc_pow}}, "neo_hookean",
                 "exact cotangent network (neo_hookean) or the paper's WLC+POW springs with the "
                 "area constraint (wlc_pow)");
  e.quantity("k_a", m.k_a, QuantityPattern(Dim::pressure, 0, inf, true, "default"), -1.0, "default",
             "wlc_pow area constraint of eq. 2.10; default: k_a = mu0");
  e.quantity("l_max ratio", m.l_max_ratio, QuantityPattern(Dim::none, 1, inf, false), "5",
             "wlc_pow: l_max / l0 of the WLC springs");
  e.quantity("pow exponent", m.pow_exponent, QuantityPattern(Dim::none, 0, inf, false), "2",
             "wlc_pow: exponent m of the POW springs (eq. 2.8)");
  if (!where.stabilisers)
    return;
  e.section(where.network, particles);
  e.quantity("matrix bending stiffness", m.bending_stiffness,
             QuantityPattern(Dim::energy, 0, inf, true), "0",
             "stabilising hinge bending D of the matrix surface (not in the paper; 0: term "
             "absent; docs/dpd-engine.md)");
  e.quantity("matrix curvature difference stiffness", m.curvature_difference_stiffness,
             QuantityPattern(Dim::energy, 0, inf, true, "default"), -1.0, "default",
             "stabiliser D against wrinkling of the matrix surface that leaves homogeneous states "
             "untouched (not in the paper; 0: term absent; default: 250 mu0 H l0^2 on tubes with "
             "fibres, absent otherwise; docs/dpd-engine.md)");
}

void entries_of(Entries& e, dpd::FibreConfig& f) {
  using L = dpd::FibreConfig::Layout;
  using R = dpd::FibreConfig::EndRows;
  e.section("material");
  e.selection<L>("fibre layout", f.layout,
                 {{"none", L::none}, {"two_fibre", L::two_fibre}, {"four_fibre", L::four_fibre}},
                 "two_fibre",
                 "collagen families: none, ±alpha, or ±alpha + circumferential + axial");
  e.quantity("alpha", f.alpha_deg, QuantityPattern(Dim::angle, 0, 90), "30 deg",
             "diagonal fibre angle from the tube axis (sheet: from the y axis)");
  e.quantity("kappa", f.kappa, QuantityPattern(Dim::none, 0, 1.0 / 3.0), "0",
             "GOH dispersion of every fibre family (the DPD: DispersedFibreSprings)");
  family_entries(e, "material/diagonal fibres", f.diagonal, "996.6 kPa", "524.6", "±alpha");
  family_entries(e, "material/circumferential fibres", f.circumferential, "0 kPa", "0",
                 "the four-fibre circumferential (sheet: x) family");
  family_entries(e, "material/axial fibres", f.axial, "0 kPa", "0",
                 "the four-fibre axial (sheet: y) family");
  e.section("dpd", lattice);
  e.quantity("fibre l0", f.l0, QuantityPattern(Dim::length, 0, inf, false, "default"), 0.0,
             "default", "requested fibre diamond side; default: from the matrix mesh");
  e.quantity("k_mf", f.k_mf, QuantityPattern(Dim::stiffness, 0, inf, false, "default"), -1.0,
             "default",
             "fibre-matrix binding; default 1e4 mu0 H, raised by a quasi-static run wherever a "
             "load step ends with the fibres sliding beyond the binding slip target");
  e.quantity("binding slip target", f.binding_slip_target, QuantityPattern(Dim::none, 0, 1), "0.01",
             "with the default k_mf: largest fibre-matrix binding distance of a converged load "
             "step, as a fraction of the lattice edge, before k_mf is raised and the step solved "
             "again (0: k_mf fixed; docs/dpd-engine.md)");
  e.selection<R>("fibre end rows", f.end_rows,
                 {{"end planes", R::on_end_planes}, {"lattice", R::lattice}, {"cut", R::cut}},
                 "cut",
                 "tube: first and last fibre rows moved onto the end planes, kept at their lattice "
                 "positions inside the tube, or kept there with every fibre continued to the end "
                 "plane (cut); sheet: cut continues every fibre to the side edges, the others "
                 "trim the lattice inside them (docs/meshes.md)");
}

void entries_of(Entries& e, dpd::SolverConfig& s) {
  using M = dpd::SolverConfig::Method;
  e.section("dpd", particles);
  e.selection<M>("solver", s.method,
                 {{"newton", M::newton}, {"fire", M::fire}, {"verlet", M::verlet}}, "newton",
                 "quasi-static method");
  using L = dpd::SolverConfig::LinearSolver;
  e.selection<L>("linear solver", s.linear_solver,
                 {{"umfpack", L::umfpack}, {"cholmod", L::cholmod}, {"eigen_lu", L::eigen_lu}},
                 "umfpack", "newton: factorization of the tangent (umfpack|cholmod|eigen_lu)");
  e.quantity("force tolerance", s.force_tolerance, QuantityPattern(Dim::none, 0, 1, false), "1e-8",
             "relative force residual max|f_i| / max|applied f_i|");
  e.integer("max iterations", s.max_iterations, 1, max_int, "20000", "per load step");
  e.integer("threads", s.n_threads, 0, 64, "0",
            "threads of the DPD run's force, energy and Hessian passes (0: the program's "
            "default, MESOWALL_THREADS or every core); the results do not depend on it");
  e.integer("stagnation steps", s.stagnation_steps, 0, 1000, "2",
            "newton: short steps in a row before the stagnation shift (0: never)");
  e.quantity("time step", s.time_step, QuantityPattern(Dim::none, 0, inf, false, "default"), 0.0,
             "default", "fire/verlet time step in s; default: from the stiffest term");
  e.quantity("dissipation gamma", s.dissipation_gamma, QuantityPattern(Dim::none, 0, inf), "0",
             "verlet: DPD dissipative coefficient in mN s/mm (0: off)");
  e.quantity("temperature", s.temperature_kBT, QuantityPattern(Dim::none, 0, inf), "0",
             "verlet: DPD random-force energy kBT in mJ (0: off)");
  e.entry("seed", std::make_shared<P::Integer>(0), "1", "random streams of the verlet noise",
          Entries::Field{[&s] { return std::to_string(s.seed); },
                         [&s](const std::string& v) { s.seed = std::stoull(v); }});
}

void entries_of(Entries& e, ContinuumConfig& c) {
  e.section("continuum", thick_wall);
  e.integer("thick wall points", c.thick_wall_points, 2, 100000, "64",
            "quadrature points through the wall (thick-wall reference)");
  e.section("continuum", fe);
  e.integer("fe refinement", c.fe_refinement, 0, 6, "0", "global refinements of the FE mesh");
  e.integer("fe degree", c.fe_degree, 1, 4, "2", "FE polynomial degree");
  e.quantity("fe bulk ratio", c.fe_bulk_ratio, QuantityPattern(Dim::none, 1, inf, true, "default"),
             -1.0, "default",
             "K / mu0 of the volumetric penalty (>= 1000; default: 1e3 times the nominal wall "
             "stress at the last load over mu0, within 1e5 ... 1e8, so that the volumetric "
             "error is negligible; docs/fe.md)");
  e.integer("fe axial cells", c.fe_n_axial_cells, 1, 1000, "1",
            "coarse FE cells along the axis / y");
  e.integer("fe radial cells", c.fe_n_radial_cells, 1, 1000, "2",
            "coarse FE cells through the thickness");
  e.integer("fe circumferential cells", c.fe_n_circumferential_cells, 1, 10000, "16",
            "coarse FE cells around the tube / along x");
}

void entries_of(Entries& e, LoadingConfig& l) {
  e.section("loading");
  e.selection<Protocol>("protocol", l.protocol,
                        {{"pressure", Protocol::pressure},
                         {"axial_force", Protocol::axial_force},
                         {"edge_force", Protocol::edge_force}},
                        "pressure",
                        "what is ramped: luminal pressure (tube), axial force (tube), edge force "
                        "(sheet)");
  const QuantityPattern max_load(Dim::pressure_or_force, 0, inf, false);
  e.entry("max load", std::make_shared<QuantityPattern>(max_load), "20 kPa",
          "end of the ramp: a pressure (kPa, mmHg) or a force (mN)",
          quantity_with_unit(l.max_load, l.max_load_unit, max_load));
  e.integer("steps", l.n_steps, 1, 100000, "10", "load steps after the unloaded state");
  const QuantityPattern fixed(Dim::pressure, 0, inf);
  e.entry("fixed pressure", std::make_shared<QuantityPattern>(fixed), "0 kPa",
          "axial_force protocol: pressure held while the force is ramped",
          quantity_with_unit(l.fixed_pressure_kPa, l.fixed_pressure_unit, fixed));
  e.quantity("axial stretch", l.axial_stretch, QuantityPattern(Dim::none, 0, inf, false, "free"),
             0.0, "free", "pressure protocol: prescribed lambda_z, or free (open ends)");
  e.integer("preload steps", l.n_preload_steps, 1, 10000, "4",
            "steps ramping the held stretch or pressure before the protocol (not reported)");
  e.boolean("closed vessel axial force", l.closed_vessel_axial_force, "false",
            "report axial_force_mN = f_open - pi r_in^2 P (docs/conventions.md)");
  e.quantity("x edge force share", l.x_edge_share, QuantityPattern(Dim::none, 0, inf), "1",
             "edge_force protocol: total force on each x edge (x = 0, W) = share x load");
  e.quantity("y edge force share", l.y_edge_share, QuantityPattern(Dim::none, 0, inf), "1",
             "edge_force protocol: total force on each y edge = share x load (1:0.5, 0.5:1: the "
             "protocols of planar biaxial testing)");
}

void entries_of(Entries& e, ComparisonConfig& c) {
  e.section("comparison", no_model);
  e.selection<std::string>("reference", c.reference,
                           {{"dpd", "dpd"},
                            {"membrane", "membrane"},
                            {"thickwall", "thickwall"},
                            {"fe", "fe"},
                            {"cauchy_born", "cauchy_born"}},
                           "membrane", "model the others are compared against");
  e.quantity("relative tolerance", c.relative_tolerance, QuantityPattern(Dim::none, 0, inf), "0.02",
             "accepted max relative difference against the reference");
  e.quantity("absolute tolerance", c.absolute_tolerance, QuantityPattern(Dim::none, 0, inf), "0",
             "accepted max absolute difference (0: not used)");
}

void entries_of(Entries& e, Case& c) {
  e.section("", no_model);
  e.text("name", c.name, "", "case name = output folder <out>/<name>/; empty: the file name");
  e.text("description", c.description, "", "free text");
  e.entry("models",
          std::make_shared<P::List>(P::Selection("dpd|membrane|thickwall|fe|cauchy_born"), 1, 5),
          "dpd, membrane", "models run by default (comma separated)",
          Entries::Field{[&c] {
                           std::string s;
                           for (Model m : c.models)
                             s += (s.empty() ? "" : ", ") + to_string(m);
                           return s;
                         },
                         [&c](const std::string& v) {
                           c.models.clear();
                           for (const auto& name : dealii::Utilities::split_string_list(v, ',')) {
                             const Model m = model_from_string(trim(name));
                             if (std::find(c.models.begin(), c.models.end(), m) != c.models.end())
                               throw std::invalid_argument("model '" + trim(name) +
                                                           "' listed twice");
                             c.models.push_back(m);
                           }
                         }});
  entries_of(e, c.geometry);
  entries_of(e, c.matrix);
  entries_of(e, c.fibres);
  entries_of(e, c.solver);
  entries_of(e, c.continuum);
  entries_of(e, c.loading);
  entries_of(e, c.comparison);
}

namespace {

/// Reads every entry's declared default into its field.
class Defaults : public Entries {
 protected:
  void visit(const Info& info, const Field& field) override { field.read(info.default_value); }
};

} // namespace

void apply_defaults(const std::function<void(Entries&)>& bound) {
  Defaults d;
  bound(d);
}

} // namespace mesowall::compare::parameters
