/// @file peel_parameters.cc
/// @brief The entries of a peel case, declared once.

#include "mesowall/compare/parameters/peel_parameters.h"

#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/compare/peel_case.h"

#include <algorithm>
#include <limits>
#include <sstream>

namespace mesowall::compare::parameters {

namespace {

using Dim = QuantityPattern::Dimension;
namespace P = dealii::Patterns;
constexpr double inf = std::numeric_limits<double>::max();

/// Comma-separated items of a list entry.
std::vector<std::string> items(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream in(v);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(trim(item));
  return out;
}

template <class T>
std::string joined(const std::vector<T>& v) {
  std::ostringstream o;
  for (std::size_t k = 0; k < v.size(); ++k)
    o << (k ? ", " : "") << v[k];
  return o.str();
}

void identification(Entries& e, PeelCase& c) {
  e.section("");
  e.entry("name", std::make_shared<P::Anything>(), "", "output folder name (required)",
          Entries::Field{[&c] { return c.name; },
                         [&c](const std::string& v) {
                           if (v.find_first_of("/\\ \t") != std::string::npos)
                             throw std::invalid_argument(
                                 "must be a non-empty name without spaces or slashes");
                           c.name = v;
                         }});
  e.text("description", c.description, "", "one line for the report (default: the label)");
  e.entry("figures", std::make_shared<P::Anything>(), "fig7",
          "comparison groups, comma separated (variants of one figure are plotted together)",
          Entries::Field{[&c] { return joined(c.figures); },
                         [&c](const std::string& v) {
                           c.figures.clear();
                           for (const auto& s : items(v)) {
                             if (s.empty() || s.find_first_of("/\\ \t") != std::string::npos)
                               throw std::invalid_argument(
                                   "figure names are non-empty words without slashes");
                             c.figures.push_back(s);
                           }
                           if (c.figures.empty())
                             throw std::invalid_argument("needs at least one figure name");
                         }});
  e.text("label", c.label, "", "variant name in the figure's legend (required)");
}

void geometry(Entries& e, dpd::PeelConfig& p) {
  e.section("geometry");
  e.entry("kind", std::make_shared<P::Selection>("peel"), "peel",
          "peel: two bonded layers pulled apart (docs/delamination.md)",
          Entries::Field{[] { return std::string("peel"); }, [](const std::string&) {}});
  e.quantity("width", p.width, QuantityPattern(Dim::length, 0, inf, false), "10 mm",
             "x extent of each layer");
  e.quantity("length", p.length, QuantityPattern(Dim::length, 0, inf, false), "10 mm",
             "y extent (pulling direction)");
  e.quantity("thickness", p.thickness, QuantityPattern(Dim::length, 0, inf, false), "0.5 mm",
             "H of the two-layer wall (each layer H/2)");
  e.quantity("l0", p.l0, QuantityPattern(Dim::length, 0, inf, false), "0.206 mm",
             "requested matrix edge length");
  e.integer("refinement", p.refinement, 0, 4, "0", "each level halves l0");
  e.quantity("precrack length", p.precrack_length, QuantityPattern(Dim::length, 0, inf), "0.25 mm",
             "unbonded length at the pulled edge (snapped to a row); folded: gap 2 a0 + H/2");
  e.boolean("fold precrack", p.fold_precrack, "true",
            "start with the unbonded flaps folded into a T");
}

void fibres(Entries& e, dpd::FibreConfig& f) {
  using L = dpd::FibreConfig::Layout;
  e.section("material");
  e.selection<L>("fibres", f.layout, {{"two_fibre", L::two_fibre}, {"none", L::none}}, "two_fibre",
                 "two_fibre | none");
  e.quantity("alpha", f.alpha_deg, QuantityPattern(Dim::angle, 0, 90), "30 deg",
             "fibre angle from the pulling direction (y)");
  e.quantity("k1", f.diagonal.k1, QuantityPattern(Dim::pressure, 0, inf), "996.6 kPa", "fibre k1");
  e.quantity("k2", f.diagonal.k2, QuantityPattern(Dim::none, 0, inf), "524.6",
             "fibre k2 (dimensionless)");
  e.quantity("k_mf", f.k_mf, QuantityPattern(Dim::stiffness, 0, inf), "0.1 N/m",
             "fibre-matrix binding stiffness");
}

void interface(Entries& e, dpd::PeelConfig& p) {
  using T = dpd::PeelConfig::Truncation;
  e.section("interface");
  e.quantity("k_mm mean", p.k_mm_mean, QuantityPattern(Dim::stiffness, 0, inf, false), "0.005 N/m",
             "mean inter-layer bond stiffness");
  e.quantity("k_mm sd", p.k_mm_sd, QuantityPattern(Dim::stiffness, 0, inf), "0.0005 N/m",
             "its standard deviation");
  e.quantity("l_crit mean", p.l_crit_mean, QuantityPattern(Dim::length, 0, inf, false), "0.01 mm",
             "mean critical extension");
  e.quantity("l_crit sd", p.l_crit_sd, QuantityPattern(Dim::length, 0, inf), "0.0025 mm",
             "its standard deviation");
  e.selection<T>("truncation", p.truncation, {{"resample", T::resample}, {"clamp", T::clamp}},
                 "resample",
                 "draws <= 0: resample (normal truncated at zero) | clamp (to 1e-3 of the mean)");
}

void drive(Entries& e, dpd::PeelConfig& p) {
  e.section("drive");
  e.quantity("travel per step", p.travel_per_step,
             QuantityPattern(Dim::length, 0, inf, false, "default"), 0.0, "default",
             "grip travel per time step; default l_crit mean / 50");
  e.quantity("pull velocity", p.pull_velocity, QuantityPattern(Dim::none, 0, inf, false, "default"),
             0.0, "default", "grip speed in mm/s (overrides travel per step)");
  e.quantity("drag factor", p.drag_factor, QuantityPattern(Dim::none, 0, inf), "2",
             "lab-frame drag rate in units of c_t / length");
  e.quantity("grip drag factor", p.grip_drag_factor, QuantityPattern(Dim::none, 0, inf), "2",
             "drag on the grips' free y motion, units of c_t / length");
  e.quantity("release travel", p.release_travel, QuantityPattern(Dim::length, 0, inf), "0.2 mm",
             "grip travel after the last bond broke");
  e.quantity("end displacement", p.end_displacement,
             QuantityPattern(Dim::length, 0, inf, false, "default"), 0.0, "default",
             "grip travel at which to stop; default: full release");
  e.quantity("time step safety", p.time_step_safety, QuantityPattern(Dim::none, 0, 1, false), "0.3",
             "fraction of the stable step 2 sqrt(m / k_max)");
  e.integer("max steps", p.max_steps, 1, 1000000000L, "2000000",
            "hard limit on the number of time steps");
  e.quantity("gamma fraction", p.gamma_fraction, QuantityPattern(Dim::none, 0, 1), "0.1",
             "DPD gamma as a damping fraction per step at the stiff end");
  e.quantity("temperature", p.temperature_kBT, QuantityPattern(Dim::none, 0, inf), "0",
             "DPD random-force energy kBT in mJ (0: none)");
}

void ensemble(Entries& e, dpd::PeelConfig& p) {
  e.section("ensemble");
  e.entry("seeds", std::make_shared<P::Anything>(), "1, 2, 3, 4, 5",
          "one run per seed (bond draws and noise)",
          Entries::Field{[&p] { return joined(p.seeds); },
                         [&p](const std::string& v) {
                           std::vector<std::uint64_t> seeds;
                           for (const auto& s : items(v)) {
                             char* end = nullptr;
                             const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
                             if (s.empty() || *end != '\0' || s[0] == '-')
                               throw std::invalid_argument("seed '" + s +
                                                           "' is not a non-negative integer");
                             if (std::find(seeds.begin(), seeds.end(), x) != seeds.end())
                               throw std::invalid_argument("seed " + s + " appears twice");
                             seeds.push_back(x);
                           }
                           if (seeds.empty())
                             throw std::invalid_argument("needs at least one seed");
                           p.seeds = seeds;
                         }});
  e.integer("threads", p.n_threads, 1, 64, "2", "seeds run in parallel on this many threads");
  e.integer("output rows", p.n_output_rows, 2, 100000, "400", "rows of each peel CSV");
  e.integer("snapshots", p.n_snapshots, 0, 1000, "8",
            "VTU / positions snapshots of the first seed (0: none)");
}

void fe_mesh(Entries& e, PeelFeMesh& m) {
  e.section("fe", models({Model::fe}));
  e.quantity("cell length", m.cell_length, QuantityPattern(Dim::length, 0, inf, false), "0.125 mm",
             "FE cell size along the strip at refinement 0");
  e.integer("cells through layer", m.cells_through_layer, 1, 16, "1", "FE cells across H/2");
  e.integer("refinement", m.refinement, 0, 6, "0", "FE: each level halves the cells in y and z");
  e.quantity("grip step", m.grip_step, QuantityPattern(Dim::length, 0, inf, false), "0.02 mm",
             "FE nominal grip increment (halved on failure)");
  e.quantity("viscosity", m.viscosity, QuantityPattern(Dim::pressure, 0, inf), "0 kPa",
             "FE interface regularisation T += eta d(opening)/d(grip travel), kPa (0: none)");
}

void experiment(Entries& e, PeelExperiment& x) {
  e.section("experiment", no_model);
  e.quantity("force", x.force, QuantityPattern(Dim::stiffness, 0, inf), "0 mN/mm",
             "measured peel force per width, mean over specimens (0: none)");
  e.quantity("force sd", x.force_sd, QuantityPattern(Dim::stiffness, 0, inf), "0 mN/mm",
             "its standard deviation between specimens");
  e.text("source", x.source, "", "citation of the measurement (figure legend)");
}

} // namespace

void entries_of(Entries& e, PeelCase& c) {
  identification(e, c);
  geometry(e, c.config);
  entries_of(e, c.config.matrix, MatrixPlacement{"material", "material", false});
  fibres(e, c.config.fibres);
  interface(e, c.config);
  drive(e, c.config);
  ensemble(e, c.config);
  fe_mesh(e, c.fe);
  experiment(e, c.experiment);
}

} // namespace mesowall::compare::parameters
