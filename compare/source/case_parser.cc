/// @file case_parser.cc
/// @brief .prm case files -> compare::Case: deal.II's parse of the declared entries, then the
/// physical consistency of the case and whether its models can run it.

#include "mesowall/compare/case_parser.h"

#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/compare/parameters/parameter_file.h"
#include "mesowall/compare/parameters/peel_parameters.h"
#include "mesowall/compare/peel_case.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace mesowall::compare {

namespace {

using parameters::Entries;
using parameters::ParameterFile;

std::string fmt(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

void case_schema(Entries& e) {
  Case scratch;
  parameters::entries_of(e, scratch);
}

/// The name: the file name without .prm when the case does not give one; a plain folder name.
void check_name(Case& c, const ParameterFile& f) {
  if (c.name.empty()) {
    std::string base = c.file.substr(c.file.find_last_of('/') + 1);
    if (base.size() > 4 && base.substr(base.size() - 4) == ".prm")
      base = base.substr(0, base.size() - 4);
    c.name = base;
  }
  if (c.name.find_first_of("/\\ \t") != std::string::npos || c.name == "." || c.name == "..")
    throw f.error("name", "must be a plain folder name (no '/', '\\' or blanks)");
}

/// A wall thinner than the tube, and a mesh with at least two cells across every dimension.
void check_geometry(const Case& c, const ParameterFile& f) {
  const auto& g = c.geometry;
  if (c.is_tube() && g.thickness >= 2.0 * g.radius)
    throw f.error("geometry/thickness",
                  "must be smaller than the tube diameter 2R = " + fmt(2.0 * g.radius) + " mm");
  const double smallest =
      c.is_tube() ? std::min(2.0 * M_PI * g.radius, g.length) : std::min(g.width, g.length);
  if (g.l0 > 0.5 * smallest)
    throw f.error("dpd/l0", "larger than half the smallest wall dimension (" + fmt(smallest) +
                                " mm): the mesh would have fewer than two cells across");
}

/// The protocol fits the geometry; units, held pressure and stretch fit the protocol.
void check_loading(Case& c, const ParameterFile& f) {
  auto& l = c.loading;
  if (c.is_tube() && l.protocol == Protocol::edge_force)
    throw f.error("loading/protocol", "edge_force needs geometry kind = sheet");
  if (!c.is_tube() && l.protocol != Protocol::edge_force)
    throw f.error("loading/protocol", "a sheet is loaded by edge_force only");
  const bool force = is_force_unit(l.max_load_unit);
  if (l.protocol == Protocol::pressure && force)
    throw f.error("loading/max load", "wrong unit '" + l.max_load_unit +
                                          "' for the pressure protocol (expected kPa, Pa, MPa, "
                                          "mmHg)");
  if (l.protocol != Protocol::pressure && !l.max_load_unit.empty() && !force)
    throw f.error("loading/max load",
                  "wrong unit '" + l.max_load_unit + "' for a force protocol (expected mN, N, uN)");
  l.pressure_in_mmHg = (l.protocol == Protocol::pressure && l.max_load_unit == "mmHg") ||
                       (l.protocol == Protocol::axial_force && l.fixed_pressure_unit == "mmHg");
  if (l.protocol != Protocol::axial_force && l.fixed_pressure_kPa != 0.0)
    throw f.error("loading/fixed pressure", "only used by the axial_force protocol");
  if (l.axial_stretch > 0.0 && l.protocol != Protocol::pressure)
    throw f.error("loading/axial stretch", "a prescribed stretch needs the pressure protocol");
  for (const auto& [entry, share] : {std::pair{"loading/x edge force share", l.x_edge_share},
                                     std::pair{"loading/y edge force share", l.y_edge_share}})
    if (l.protocol != Protocol::edge_force && share != 1.0)
      throw f.error(entry, "only used by the edge_force protocol (sheets)");
  if (l.x_edge_share == 0.0 && l.y_edge_share == 0.0)
    throw f.error("loading/x edge force share", "both edge force shares are 0: nothing is loaded");
  if (l.axial_stretch > 0.0 && (l.axial_stretch < 0.2 || l.axial_stretch > 5.0))
    throw f.error("loading/axial stretch", "out of range: must be between 0.2 and 5");
  if (l.closed_vessel_axial_force && !c.is_tube())
    throw f.error("loading/closed vessel axial force", "only for tubes");
}

/// The reference is one of the case's models.
void check_comparison(const Case& c, const ParameterFile& f) {
  if (std::find(c.models.begin(), c.models.end(), model_from_string(c.comparison.reference)) ==
      c.models.end())
    throw f.error("comparison/reference", "is not one of the case's models");
}

/// Refusals of the particle model: what its lattice cannot represent.
void check_dpd_can_run(const Case& c, const ParameterFile& f) {
  if (std::find(c.models.begin(), c.models.end(), Model::dpd) == c.models.end())
    return;
  const bool fibres = c.fibres.layout != dpd::FibreConfig::Layout::none;
  if (fibres && !(c.fibres.alpha_deg > 0.0 && c.fibres.alpha_deg < 90.0))
    throw f.error("material/alpha", "the dpd fibre lattice needs 0 < alpha < 90 deg (its "
                                    "diamonds degenerate at 0 and 90)");
  if (c.is_tube()) {
    const long around = std::lround(2.0 * M_PI * c.geometry.radius / c.geometry.l0)
                        << c.geometry.refinement;
    if (around < min_particles_around)
      throw f.error("dpd/l0", "gives " + std::to_string(around) +
                                  " particles around the tube (the dpd model needs at least " +
                                  std::to_string(min_particles_around) +
                                  "; lower l0 or raise refinement)");
  }
}

/// A peel case without its kind fails the model schema on an entry of the peel schema: say so.
CaseError with_peel_hint(const CaseError& e) {
  if (e.problem.rfind("unknown", 0) != 0)
    return e;
  for (const auto& p : parameters::declared_entries([](Entries& x) {
         PeelCase scratch;
         parameters::entries_of(x, scratch);
       }))
    if (p.qualified() == e.entry || p.path == e.entry)
      return CaseError(e.file, e.line, e.entry,
                       e.problem + " (of a tube or sheet case; a peel case says kind = peel in "
                                   "subsection geometry)",
                       e.value);
  return e;
}

} // namespace

CaseKind case_kind(const std::string& text) {
  return parameters::peek_entry(text, "geometry", "kind") == "peel" ? CaseKind::peel
                                                                    : CaseKind::model;
}

CaseKind case_file_kind(const std::string& path) {
  return case_kind(read_case_text(path));
}

Case parse_case_string(const std::string& text, const std::string& file_name) {
  ParameterFile f(case_schema);
  if (case_kind(text) == CaseKind::peel)
    throw CaseError(file_name, 0, "geometry/kind",
                    "a peel case, not a tube or sheet case (read by the peel case parser)", "peel");
  try {
    f.parse(text, file_name);
  } catch (const CaseError& e) {
    throw with_peel_hint(e);
  }
  Case c;
  f.read([&c](Entries& e) { parameters::entries_of(e, c); });
  c.file = file_name;
  check_name(c, f);
  check_geometry(c, f);
  check_loading(c, f);
  check_comparison(c, f);
  check_dpd_can_run(c, f);
  return c;
}

std::string read_case_text(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw CaseError(path, 0, "-", "cannot open the case file", path);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad())
    throw CaseError(path, 0, "-", "cannot read the case file", path);
  return s.str();
}

Case parse_case_file(const std::string& path) {
  return parse_case_string(read_case_text(path), path);
}

std::string case_template() {
  return parameters::template_text(
      case_schema, "mesowall case file (tube or sheet): every entry at its default\n"
                   "units: mm, kPa, mN, deg unless written after the number");
}

} // namespace mesowall::compare
