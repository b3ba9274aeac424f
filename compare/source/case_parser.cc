/// @file case_parser.cc
/// @brief .prm case files -> compare::Case: declared entries with patterns, a line-aware
/// pre-scan that reports file:line:entry, deal.II's parse, then physical consistency checks.

#include "mesowall/compare/case_parser.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

namespace mesowall::compare {

namespace {

using Dim = QuantityPattern::Dimension;
namespace P = dealii::Patterns;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Units of each dimension: name -> factor to the SPEC §1 unit.
const std::vector<std::pair<std::string, double>>& units_of(Dim d) {
  static const std::vector<std::pair<std::string, double>> none{};
  static const std::vector<std::pair<std::string, double>> length{
      {"mm", 1.0}, {"um", 1e-3}, {"µm", 1e-3}, {"cm", 10.0}, {"m", 1000.0}};
  static const std::vector<std::pair<std::string, double>> pressure{
      {"kPa", 1.0}, {"Pa", 1e-3}, {"MPa", 1000.0}, {"mmHg", mmHg_in_kPa}};
  static const std::vector<std::pair<std::string, double>> force{
      {"mN", 1.0}, {"N", 1000.0}, {"uN", 1e-3}, {"µN", 1e-3}};
  static const std::vector<std::pair<std::string, double>> stiffness{{"mN/mm", 1.0}, {"N/m", 1.0}};
  static const std::vector<std::pair<std::string, double>> energy{
      {"mN*mm", 1.0}, {"uJ", 1.0}, {"µJ", 1.0}, {"mJ", 1000.0}, {"N*m", 1e6}};
  static const std::vector<std::pair<std::string, double>> angle{{"deg", 1.0},
                                                                 {"rad", 180.0 / M_PI}};
  static std::vector<std::pair<std::string, double>> both = [] {
    auto v = pressure;
    v.insert(v.end(), force.begin(), force.end());
    return v;
  }();
  switch (d) {
  case Dim::none:
    return none;
  case Dim::length:
    return length;
  case Dim::pressure:
    return pressure;
  case Dim::force:
    return force;
  case Dim::pressure_or_force:
    return both;
  case Dim::stiffness:
    return stiffness;
  case Dim::angle:
    return angle;
  case Dim::energy:
    return energy;
  }
  return none;
}

std::string unit_list(Dim d) {
  std::string s;
  for (const auto& u : units_of(d))
    s += (s.empty() ? "" : ", ") + u.first;
  return s;
}

std::string default_unit(Dim d) {
  switch (d) {
  case Dim::length:
    return "mm";
  case Dim::pressure:
    return "kPa";
  case Dim::force:
    return "mN";
  case Dim::pressure_or_force:
    return "kPa or mN";
  case Dim::stiffness:
    return "mN/mm";
  case Dim::angle:
    return "deg";
  case Dim::energy:
    return "mN*mm";
  default:
    return "";
  }
}

/// Splits "<number> [unit]"; returns false if there is no number.
bool split_quantity(const std::string& v, double& x, std::string& unit) {
  const std::string s = trim(v);
  if (s.empty())
    return false;
  const char* begin = s.c_str();
  char* end = nullptr;
  x = std::strtod(begin, &end);
  if (end == begin)
    return false;
  unit = trim(std::string(end));
  return std::isfinite(x);
}

std::string fmt(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

} // namespace

// ------------------------------------------------------------------------------------------------

CaseError::CaseError(const std::string& file_, int line_, const std::string& entry_,
                     const std::string& what_, const std::string& value_)
    : std::runtime_error(file_ + ":" + std::to_string(line_) + ": entry '" + entry_ +
                         "': " + what_ + " (value '" + value_ + "')")
    , file(file_)
    , line(line_)
    , entry(entry_)
    , problem(what_)
    , value(value_) {}

QuantityPattern::QuantityPattern(Dimension d, double min, double max, bool min_inclusive,
                                 std::string keyword)
    : dim_(d)
    , min_(min)
    , max_(max)
    , min_inclusive_(min_inclusive)
    , keyword_(std::move(keyword)) {}

bool QuantityPattern::match(const std::string& value) const {
  return explain(value).empty();
}

std::string QuantityPattern::description(const OutputStyle) const {
  std::string s = "[Quantity";
  if (dim_ != Dim::none)
    s += " in " + unit_list(dim_) + " (default unit " + default_unit(dim_) + ")";
  s += " range " + std::string(min_inclusive_ ? "[" : "(") + fmt(min_) + ", " + fmt(max_) + "]";
  if (!keyword_.empty())
    s += " or '" + keyword_ + "'";
  return s + "]";
}

std::unique_ptr<dealii::Patterns::PatternBase> QuantityPattern::clone() const {
  return std::make_unique<QuantityPattern>(*this);
}

std::string QuantityPattern::explain(const std::string& value) const {
  const std::string v = trim(value);
  if (v.empty())
    return "missing value";
  if (!keyword_.empty() && v == keyword_)
    return "";
  double x;
  std::string unit;
  if (!split_quantity(v, x, unit))
    return "not a number" + std::string(dim_ == Dim::none ? "" : " with a unit");
  double factor = 1.0;
  if (!unit.empty()) {
    const auto& us = units_of(dim_);
    auto it = std::find_if(us.begin(), us.end(), [&](const auto& u) { return u.first == unit; });
    if (it == us.end())
      return dim_ == Dim::none ? "unexpected unit '" + unit + "' (dimensionless entry)"
                               : "wrong unit '" + unit + "' (expected " + unit_list(dim_) + ")";
    factor = it->second;
  }
  (void)factor;
  // Range checks are done in the value as written converted to the SPEC unit.
  const double y = x * factor;
  const bool below = min_inclusive_ ? y < min_ : y <= min_;
  if (below || y > max_) {
    std::string range;
    if (max_ == std::numeric_limits<double>::max())
      range = std::string(min_inclusive_ ? ">= " : "> ") + fmt(min_);
    else
      range = "between " + fmt(min_) + " and " + fmt(max_);
    return "out of range: must be " + range + (dim_ == Dim::none ? "" : " " + default_unit(dim_));
  }
  return "";
}

double QuantityPattern::convert(const std::string& value, std::string* unit) const {
  const std::string e = explain(value);
  if (!e.empty())
    throw std::invalid_argument(e);
  return parse_quantity(value, dim_, unit);
}

double parse_quantity(const std::string& value, QuantityPattern::Dimension d, std::string* unit) {
  double x;
  std::string u;
  if (!split_quantity(value, x, u))
    throw std::invalid_argument("not a number: '" + value + "'");
  if (unit)
    *unit = u;
  if (u.empty())
    return x;
  for (const auto& p : units_of(d))
    if (p.first == u)
      return x * p.second;
  throw std::invalid_argument("wrong unit '" + u + "' (expected " + unit_list(d) + ")");
}

// ------------------------------------------------------------------------------------------------
// The declared entries.

namespace {

struct EntryDef {
  std::string path; ///< subsection path, "a/b"; "" at top level
  std::string name;
  std::string default_value;
  std::shared_ptr<P::PatternBase> pattern;
  std::string doc;
  std::string qualified() const { return path.empty() ? name : path + "/" + name; }
};

constexpr double inf = std::numeric_limits<double>::max();

std::shared_ptr<P::PatternBase> Q(Dim d, double min, double max = inf, bool incl = true,
                                  std::string kw = "") {
  return std::make_shared<QuantityPattern>(d, min, max, incl, kw);
}
std::shared_ptr<P::PatternBase> S(const std::string& sel) {
  return std::make_shared<P::Selection>(sel);
}
std::shared_ptr<P::PatternBase> I(int min, int max = P::Integer::max_int_value) {
  return std::make_shared<P::Integer>(min, max);
}

const std::vector<EntryDef>& entry_table() {
  static const std::vector<EntryDef> t = {
      {"", "name", "", std::make_shared<P::Anything>(),
       "case name = output folder <out>/<name>/; empty: the file name without .prm"},
      {"", "description", "", std::make_shared<P::Anything>(), "free text"},
      {"", "models", "dpd, membrane",
       std::make_shared<P::List>(P::Selection("dpd|membrane|thickwall|fe|cauchy_born"), 1, 5),
       "models run by default (comma separated)"},

      {"geometry", "kind", "tube", S("tube|sheet"), "tube or planar sheet"},
      {"geometry", "radius", "4.745 mm", Q(Dim::length, 0, inf, false),
       "tube mid-surface radius R of the stress-free wall"},
      {"geometry", "length", "10 mm", Q(Dim::length, 0, inf, false),
       "tube axial length / sheet length along y"},
      {"geometry", "width", "10 mm", Q(Dim::length, 0, inf, false), "sheet width along x"},
      {"geometry", "thickness", "0.43 mm", Q(Dim::length, 0, inf, false), "wall thickness H"},

      {"material", "fibre layout", "two_fibre", S("none|two_fibre|four_fibre"),
       "collagen families: none, ±alpha, or ±alpha + circumferential + axial"},
      {"material", "mu0", "7.64 kPa", Q(Dim::pressure, 0, inf, false), "matrix shear modulus"},
      {"material", "alpha", "30 deg", Q(Dim::angle, 0, 90),
       "diagonal fibre angle from the tube axis (sheet: from the y axis)"},
      {"material", "kappa", "0", Q(Dim::none, 0, 1.0 / 3.0),
       "GOH dispersion (continuum only; the DPD lattice is kappa = 0)"},
      {"material/diagonal fibres", "k1", "996.6 kPa", Q(Dim::pressure, 0), "HGO k1 of ±alpha"},
      {"material/diagonal fibres", "k2", "524.6", Q(Dim::none, 0), "HGO k2 of ±alpha"},
      {"material/circumferential fibres", "k1", "0 kPa", Q(Dim::pressure, 0),
       "four-fibre: k1 of the circumferential (sheet: x) family"},
      {"material/circumferential fibres", "k2", "0", Q(Dim::none, 0), "four-fibre: k2"},
      {"material/axial fibres", "k1", "0 kPa", Q(Dim::pressure, 0),
       "four-fibre: k1 of the axial (sheet: y) family"},
      {"material/axial fibres", "k2", "0", Q(Dim::none, 0), "four-fibre: k2"},

      {"dpd", "matrix model", "neo_hookean", S("neo_hookean|wlc_pow"),
       "exact cotangent network (neo_hookean) or the paper's WLC+POW (wlc_pow)"},
      {"dpd", "l0", "1.485 mm", Q(Dim::length, 0, inf, false), "requested matrix edge length"},
      {"dpd", "fibre l0", "default", Q(Dim::length, 0, inf, false, "default"),
       "requested fibre diamond side; default: from the matrix mesh"},
      {"dpd", "refinement", "0", I(0, 6), "each level halves l0 (about 4x the particles)"},
      {"dpd", "k_a", "default", Q(Dim::pressure, 0, inf, true, "default"),
       "area constraint of eq. 2.10; default: k_a = mu0"},
      {"dpd", "l_max ratio", "5", Q(Dim::none, 1, inf, false), "l_max / l0 of the WLC springs"},
      {"dpd", "pow exponent", "2", Q(Dim::none, 0, inf, false), "m of eq. 2.8"},
      {"dpd", "k_mf", "default", Q(Dim::stiffness, 0, inf, false, "default"),
       "fibre-matrix binding; default 1e4 mu0 H"},
      {"dpd", "matrix bending stiffness", "0", Q(Dim::energy, 0, inf, true),
       "stabilising hinge bending D of the matrix surface (mN*mm, not in the paper; 0: term "
       "absent; docs/dpd-engine.md)"},
      {"dpd", "matrix curvature difference stiffness", "default",
       Q(Dim::energy, 0, inf, true, "default"),
       "stabiliser D against wrinkling of the matrix surface that leaves homogeneous states "
       "untouched (mN*mm, not in the paper; 0: term absent; default: 250 mu0 H l0^2 with fibres; "
       "docs/dpd-engine.md)"},
      {"dpd", "fibre end rows", "cut", S("end planes|lattice|cut"),
       "tube: first and last fibre rows moved onto the end planes, kept at their lattice "
       "positions inside the tube, or kept there with every fibre continued to the end plane "
       "(cut; docs/meshes.md)"},
      {"dpd", "solver", "newton", S("newton|fire|verlet"), "quasi-static method"},
      {"dpd", "force tolerance", "1e-8", Q(Dim::none, 0, 1, false),
       "relative force residual max|f_i| / max|applied f_i|"},
      {"dpd", "max iterations", "20000", I(1), "per load step"},
      {"dpd", "threads", "1", I(1, 64), "threads of the DPD run"},

      {"continuum", "thick wall points", "64", I(2, 100000),
       "quadrature points through the wall (thick-wall reference)"},
      {"continuum", "fe refinement", "0", I(0, 6), "global refinements of the FE mesh"},
      {"continuum", "fe degree", "2", I(1, 4), "FE polynomial degree"},
      {"continuum", "fe bulk ratio", "100000", Q(Dim::none, 1, inf),
       "K / mu0 (SPEC §2: >= 1000; the default makes the volumetric error negligible)"},
      {"continuum", "fe axial cells", "1", I(1, 1000), "coarse FE cells along the axis / y"},
      {"continuum", "fe radial cells", "2", I(1, 1000), "coarse FE cells through the thickness"},
      {"continuum", "fe circumferential cells", "16", I(1, 10000),
       "coarse FE cells around the tube / along x"},

      {"loading", "protocol", "pressure", S("pressure|axial_force|edge_force"),
       "what is ramped: luminal pressure (tube), axial force (tube), edge force (sheet)"},
      {"loading", "max load", "20 kPa", Q(Dim::pressure_or_force, 0, inf, false),
       "end of the ramp: a pressure (kPa, mmHg) or a force (mN)"},
      {"loading", "steps", "10", I(1, 100000), "load steps after the unloaded state"},
      {"loading", "fixed pressure", "0 kPa", Q(Dim::pressure, 0),
       "axial_force protocol: pressure held while the force is ramped"},
      {"loading", "axial stretch", "free", Q(Dim::none, 0, inf, false, "free"),
       "pressure protocol: prescribed lambda_z, or free (open ends)"},
      {"loading", "preload steps", "4", I(1, 10000),
       "steps ramping the held stretch or pressure before the protocol (not reported)"},
      {"loading", "closed vessel axial force", "false", std::make_shared<P::Bool>(),
       "report axial_force_mN = f_open - pi r_in^2 P (SPEC §5)"},

      {"comparison", "reference", "membrane", S("dpd|membrane|thickwall|fe|cauchy_born"),
       "model the others are compared against"},
      {"comparison", "relative tolerance", "0.02", Q(Dim::none, 0),
       "accepted max relative difference against the reference"},
      {"comparison", "absolute tolerance", "0", Q(Dim::none, 0),
       "accepted max absolute difference (0: not used)"},
  };
  return t;
}

std::set<std::string> subsection_paths() {
  std::set<std::string> s;
  for (const auto& e : entry_table()) {
    std::string p = e.path;
    while (!p.empty()) {
      s.insert(p);
      const auto k = p.rfind('/');
      p = k == std::string::npos ? "" : p.substr(0, k);
    }
  }
  return s;
}

const EntryDef* find_entry(const std::string& path, const std::string& name) {
  for (const auto& e : entry_table())
    if (e.path == path && e.name == name)
      return &e;
  return nullptr;
}

/// Where each entry was set in the file and with what value.
struct Location {
  int line;
  std::string value;
};
using Locations = std::map<std::string, Location>; // qualified name -> location

std::string join_path(const std::vector<std::string>& stack) {
  std::string p;
  for (const auto& s : stack)
    p += (p.empty() ? "" : "/") + s;
  return p;
}

/// Line-aware structural and pattern check of the whole file (mirrors deal.II's .prm grammar:
/// '#' comments, trailing '\' continuation, subsection/end/set).
Locations pre_scan(const std::string& text, const std::string& file) {
  Locations loc;
  const auto subsections = subsection_paths();
  std::vector<std::string> stack;
  std::vector<int> stack_lines;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const int start_line = line_no;
    std::string line = raw;
    // continuation lines
    while (!trim(line).empty() && trim(line).back() == '\\') {
      std::string next;
      if (!std::getline(in, next))
        break;
      ++line_no;
      std::string t = trim(line);
      t.pop_back();
      line = t + " " + trim(next);
    }
    const auto hash = line.find('#');
    if (hash != std::string::npos)
      line = line.substr(0, hash);
    line = trim(line);
    if (line.empty())
      continue;
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "subsection") {
      const std::string name = trim(line.substr(10));
      stack.push_back(name);
      stack_lines.push_back(start_line);
      const std::string p = join_path(stack);
      if (name.empty())
        throw CaseError(file, start_line, join_path(stack), "subsection without a name", line);
      if (!subsections.count(p))
        throw CaseError(file, start_line, p, "unknown subsection", name);
    } else if (keyword == "end") {
      if (trim(line) != "end")
        throw CaseError(file, start_line, join_path(stack), "unexpected text after 'end'", line);
      if (stack.empty())
        throw CaseError(file, start_line, "end", "'end' without an open subsection", line);
      stack.pop_back();
      stack_lines.pop_back();
    } else if (keyword == "set") {
      const std::string rest = trim(line.substr(3));
      const auto eq = rest.find('=');
      const std::string path = join_path(stack);
      if (eq == std::string::npos) {
        const std::string q = path.empty() ? rest : path + "/" + rest;
        throw CaseError(file, start_line, q, "missing '=' and value", "");
      }
      const std::string name = trim(rest.substr(0, eq));
      const std::string value = trim(rest.substr(eq + 1));
      const std::string q = path.empty() ? name : path + "/" + name;
      const EntryDef* def = find_entry(path, name);
      if (!def)
        throw CaseError(file, start_line, q,
                        path.empty() ? "unknown entry at top level"
                                     : "unknown entry in subsection '" + path + "'",
                        value);
      if (auto it = loc.find(q); it != loc.end())
        throw CaseError(file, start_line, q,
                        "set twice (first on line " + std::to_string(it->second.line) + ")", value);
      if (auto qp = dynamic_cast<const QuantityPattern*>(def->pattern.get())) {
        const std::string e = qp->explain(value);
        if (!e.empty())
          throw CaseError(file, start_line, q, e, value);
      } else if (value.empty() && def->name != "name" && def->name != "description") {
        throw CaseError(file, start_line, q, "missing value", value);
      } else if (!def->pattern->match(value)) {
        throw CaseError(file, start_line, q,
                        "does not match " + def->pattern->description(P::PatternBase::Text), value);
      }
      loc[q] = Location{start_line, value};
    } else if (keyword == "include") {
      throw CaseError(file, start_line, "include",
                      "include is not supported: a case must be self-contained", line);
    } else {
      throw CaseError(file, start_line, join_path(stack),
                      "cannot parse line (expected subsection, set or end)", line);
    }
  }
  if (!stack.empty())
    throw CaseError(file, stack_lines.back(), join_path(stack),
                    "subsection not closed by 'end' before the end of the file", stack.back());
  return loc;
}

/// Line of an entry in the file by scanning (used when deal.II's message lacks it).
int scan_line_of(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string raw;
  int n = 0;
  const std::regex re("^\\s*set\\s+" +
                      std::regex_replace(name, std::regex("[.^$|()\\[\\]{}*+?\\\\]"), "\\$&") +
                      "\\s*=");
  while (std::getline(in, raw)) {
    ++n;
    if (std::regex_search(raw, re))
      return n;
  }
  return 0;
}

/// Runs deal.II's own parser; its exceptions are re-worded as CaseError.
void dealii_parse(dealii::ParameterHandler& prm, const std::string& text, const std::string& file) {
  try {
    std::istringstream in(text);
    prm.parse_input(in, file, "", false);
  } catch (const dealii::ExceptionBase& e) {
    std::ostringstream o;
    e.print_info(o);
    const std::string msg = o.str();
    std::smatch m;
    int line = 0;
    std::string entry = "?";
    std::string value;
    if (std::regex_search(msg, m, std::regex("Line <(\\d+)>")))
      line = std::stoi(m[1]);
    if (std::regex_search(msg, m, std::regex("entry named\\s+(.+?)\\s*\\n")))
      entry = trim(m[1]);
    if (std::regex_search(msg, m, std::regex("entry value\\s+(.+?)\\s*\\n")))
      value = trim(m[1]);
    if (line == 0 && entry != "?")
      line = scan_line_of(text, entry);
    std::string what = trim(std::regex_replace(msg, std::regex("\\s+"), " "));
    throw CaseError(file, line, entry, "rejected by the parameter parser: " + what, value);
  }
}

Case to_case(dealii::ParameterHandler& prm, const Locations& loc, const std::string& file) {
  auto where = [&](const std::string& q) {
    auto it = loc.find(q);
    return it == loc.end() ? Location{0, ""} : it->second;
  };
  auto fail = [&](const std::string& q, const std::string& what) -> CaseError {
    const Location l = where(q);
    std::string v = l.value;
    if (l.line == 0) {
      const auto k = q.rfind('/');
      std::string path = k == std::string::npos ? "" : q.substr(0, k);
      const EntryDef* d = find_entry(path, k == std::string::npos ? q : q.substr(k + 1));
      v = d ? d->default_value + " (default)" : "";
    }
    return CaseError(file, l.line, q, what, v);
  };
  auto enter = [&](const std::string& path) {
    std::vector<std::string> parts;
    std::string p;
    std::istringstream s(path);
    while (std::getline(s, p, '/'))
      prm.enter_subsection(p);
    return static_cast<int>(std::count(path.begin(), path.end(), '/')) + (path.empty() ? 0 : 1);
  };
  auto leave = [&](int n) {
    for (int i = 0; i < n; ++i)
      prm.leave_subsection();
  };
  auto get = [&](const std::string& path, const std::string& name) {
    const int n = enter(path);
    const std::string v = prm.get(name);
    leave(n);
    return trim(v);
  };
  auto qty = [&](const std::string& path, const std::string& name, Dim d,
                 std::string* unit = nullptr) { return parse_quantity(get(path, name), d, unit); };
  auto integer = [&](const std::string& path, const std::string& name) {
    return std::stoi(get(path, name));
  };

  Case c;
  c.file = file;
  c.name = get("", "name");
  if (c.name.empty()) {
    std::string base = file.substr(file.find_last_of('/') + 1);
    if (base.size() > 4 && base.substr(base.size() - 4) == ".prm")
      base = base.substr(0, base.size() - 4);
    c.name = base;
  }
  if (c.name.find_first_of("/\\ \t") != std::string::npos || c.name == "." || c.name == "..")
    throw fail("name", "must be a plain folder name (no '/', '\\' or blanks)");
  c.description = get("", "description");
  {
    c.models.clear();
    const auto list = dealii::Utilities::split_string_list(get("", "models"), ',');
    for (const auto& m : list) {
      const Model model = model_from_string(trim(m));
      if (std::find(c.models.begin(), c.models.end(), model) != c.models.end())
        throw fail("models", "model '" + trim(m) + "' listed twice");
      c.models.push_back(model);
    }
  }

  // geometry
  c.geometry.kind = get("geometry", "kind") == "sheet" ? dpd::GeometryConfig::Kind::sheet
                                                       : dpd::GeometryConfig::Kind::tube;
  c.geometry.radius = qty("geometry", "radius", Dim::length);
  c.geometry.length = qty("geometry", "length", Dim::length);
  c.geometry.width = qty("geometry", "width", Dim::length);
  c.geometry.thickness = qty("geometry", "thickness", Dim::length);
  if (c.is_tube() && c.geometry.thickness >= 2.0 * c.geometry.radius)
    throw fail("geometry/thickness", "must be smaller than the tube diameter 2R = " +
                                         fmt(2.0 * c.geometry.radius) + " mm");

  // material
  {
    const std::string l = get("material", "fibre layout");
    c.material.layout = l == "none"        ? dpd::FibreConfig::Layout::none
                        : l == "two_fibre" ? dpd::FibreConfig::Layout::two_fibre
                                           : dpd::FibreConfig::Layout::four_fibre;
  }
  c.material.mu0 = qty("material", "mu0", Dim::pressure);
  c.material.alpha_deg = qty("material", "alpha", Dim::angle);
  c.material.kappa = qty("material", "kappa", Dim::none);
  c.material.diagonal = {qty("material/diagonal fibres", "k1", Dim::pressure),
                         qty("material/diagonal fibres", "k2", Dim::none)};
  c.material.circumferential = {qty("material/circumferential fibres", "k1", Dim::pressure),
                                qty("material/circumferential fibres", "k2", Dim::none)};
  c.material.axial = {qty("material/axial fibres", "k1", Dim::pressure),
                      qty("material/axial fibres", "k2", Dim::none)};

  // dpd
  c.dpd.matrix_model = get("dpd", "matrix model") == "wlc_pow"
                           ? dpd::MatrixConfig::Model::wlc_pow
                           : dpd::MatrixConfig::Model::neo_hookean;
  c.dpd.l0 = qty("dpd", "l0", Dim::length);
  {
    const std::string v = get("dpd", "fibre l0");
    c.dpd.fibre_l0 = v == "default" ? 0.0 : parse_quantity(v, Dim::length);
  }
  c.dpd.refinement = integer("dpd", "refinement");
  {
    const std::string v = get("dpd", "k_a");
    c.dpd.k_a = v == "default" ? -1.0 : parse_quantity(v, Dim::pressure);
  }
  c.dpd.l_max_ratio = qty("dpd", "l_max ratio", Dim::none);
  c.dpd.pow_exponent = qty("dpd", "pow exponent", Dim::none);
  c.dpd.bending_stiffness = qty("dpd", "matrix bending stiffness", Dim::energy);
  {
    const std::string v = get("dpd", "matrix curvature difference stiffness");
    c.dpd.curvature_difference_stiffness = v == "default" ? -1.0 : parse_quantity(v, Dim::energy);
  }
  {
    const std::string v = get("dpd", "k_mf");
    c.dpd.k_mf = v == "default" ? -1.0 : parse_quantity(v, Dim::stiffness);
  }
  {
    const std::string v = get("dpd", "fibre end rows");
    c.dpd.fibre_end_rows = v == "lattice" ? dpd::FibreConfig::EndRows::lattice
                           : v == "cut"   ? dpd::FibreConfig::EndRows::cut
                                          : dpd::FibreConfig::EndRows::on_end_planes;
  }
  {
    const std::string m = get("dpd", "solver");
    c.dpd.method = m == "fire"     ? dpd::SolverConfig::Method::fire
                   : m == "verlet" ? dpd::SolverConfig::Method::verlet
                                   : dpd::SolverConfig::Method::newton;
  }
  c.dpd.force_tolerance = qty("dpd", "force tolerance", Dim::none);
  c.dpd.max_iterations = integer("dpd", "max iterations");
  c.dpd.n_threads = integer("dpd", "threads");
  const double smallest = c.is_tube() ? std::min(2.0 * M_PI * c.geometry.radius, c.geometry.length)
                                      : std::min(c.geometry.width, c.geometry.length);
  if (c.dpd.l0 > 0.5 * smallest)
    throw fail("dpd/l0", "larger than half the smallest wall dimension (" + fmt(smallest) +
                             " mm): the mesh would have fewer than two cells across");

  // continuum
  c.continuum.thick_wall_points = integer("continuum", "thick wall points");
  c.continuum.fe_refinement = integer("continuum", "fe refinement");
  c.continuum.fe_degree = integer("continuum", "fe degree");
  c.continuum.fe_bulk_ratio = qty("continuum", "fe bulk ratio", Dim::none);
  c.continuum.fe_n_axial_cells = integer("continuum", "fe axial cells");
  c.continuum.fe_n_radial_cells = integer("continuum", "fe radial cells");
  c.continuum.fe_n_circumferential_cells = integer("continuum", "fe circumferential cells");

  // loading
  {
    const std::string p = get("loading", "protocol");
    c.loading.protocol = p == "pressure"      ? Protocol::pressure
                         : p == "axial_force" ? Protocol::axial_force
                                              : Protocol::edge_force;
    if (c.is_tube() && c.loading.protocol == Protocol::edge_force)
      throw fail("loading/protocol", "edge_force needs geometry kind = sheet");
    if (!c.is_tube() && c.loading.protocol != Protocol::edge_force)
      throw fail("loading/protocol", "a sheet is loaded by edge_force only");
  }
  {
    std::string unit;
    const std::string v = get("loading", "max load");
    const double x = parse_quantity(v, Dim::pressure_or_force, &unit);
    const bool is_force_unit = unit == "mN" || unit == "N" || unit == "uN" || unit == "µN";
    if (c.loading.protocol == Protocol::pressure && is_force_unit)
      throw fail("loading/max load", "wrong unit '" + unit +
                                         "' for the pressure protocol (expected kPa, Pa, MPa, "
                                         "mmHg)");
    if (c.loading.protocol != Protocol::pressure && !unit.empty() && !is_force_unit)
      throw fail("loading/max load",
                 "wrong unit '" + unit + "' for a force protocol (expected mN, N, uN)");
    c.loading.max_load = x;
    c.loading.pressure_in_mmHg = c.loading.protocol == Protocol::pressure && unit == "mmHg";
  }
  c.loading.n_steps = integer("loading", "steps");
  {
    std::string unit;
    c.loading.fixed_pressure_kPa = qty("loading", "fixed pressure", Dim::pressure, &unit);
    if (c.loading.protocol == Protocol::axial_force && unit == "mmHg")
      c.loading.pressure_in_mmHg = true;
    if (c.loading.protocol != Protocol::axial_force && c.loading.fixed_pressure_kPa != 0.0)
      throw fail("loading/fixed pressure", "only used by the axial_force protocol");
  }
  {
    const std::string v = get("loading", "axial stretch");
    c.loading.axial_stretch = v == "free" ? 0.0 : parse_quantity(v, Dim::none);
    if (c.loading.axial_stretch > 0.0 && c.loading.protocol != Protocol::pressure)
      throw fail("loading/axial stretch", "a prescribed stretch needs the pressure protocol");
    if (c.loading.axial_stretch > 0.0 &&
        (c.loading.axial_stretch < 0.2 || c.loading.axial_stretch > 5.0))
      throw fail("loading/axial stretch", "out of range: must be between 0.2 and 5");
  }
  c.loading.n_preload_steps = integer("loading", "preload steps");
  c.loading.closed_vessel_axial_force = get("loading", "closed vessel axial force") == "true";
  if (c.loading.closed_vessel_axial_force && !c.is_tube())
    throw fail("loading/closed vessel axial force", "only for tubes");

  // comparison
  c.comparison.reference = get("comparison", "reference");
  if (std::find(c.models.begin(), c.models.end(), model_from_string(c.comparison.reference)) ==
      c.models.end())
    throw fail("comparison/reference", "is not one of the case's models");
  c.comparison.relative_tolerance = qty("comparison", "relative tolerance", Dim::none);
  c.comparison.absolute_tolerance = qty("comparison", "absolute tolerance", Dim::none);
  return c;
}

} // namespace

void declare_case_parameters(dealii::ParameterHandler& prm) {
  for (const auto& e : entry_table()) {
    std::vector<std::string> parts;
    {
      std::istringstream s(e.path);
      std::string p;
      while (std::getline(s, p, '/'))
        parts.push_back(p);
    }
    for (const auto& p : parts)
      prm.enter_subsection(p);
    prm.declare_entry(e.name, e.default_value, *e.pattern, e.doc);
    for (std::size_t i = 0; i < parts.size(); ++i)
      prm.leave_subsection();
  }
}

Case parse_case_string(const std::string& text, const std::string& file_name) {
  const Locations loc = pre_scan(text, file_name);
  dealii::ParameterHandler prm;
  declare_case_parameters(prm);
  dealii_parse(prm, text, file_name);
  return to_case(prm, loc, file_name);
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
  std::ostringstream o;
  o << "# mesowall case file: every entry at its default (units: mm, kPa, mN; SPEC §1)\n";
  std::vector<std::string> open;
  for (const auto& e : entry_table()) {
    std::vector<std::string> parts;
    std::istringstream s(e.path);
    std::string p;
    while (std::getline(s, p, '/'))
      parts.push_back(p);
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common])
      ++common;
    while (open.size() > common) {
      open.pop_back();
      o << std::string(2 * open.size(), ' ') << "end\n";
    }
    while (open.size() < parts.size()) {
      o << std::string(2 * open.size(), ' ') << "subsection " << parts[open.size()] << "\n";
      open.push_back(parts[open.size()]);
    }
    const std::string ind(2 * open.size(), ' ');
    o << ind << "# " << e.doc << "\n"
      << ind << "set " << e.name << " = " << e.default_value << "\n";
  }
  while (!open.empty()) {
    open.pop_back();
    o << std::string(2 * open.size(), ' ') << "end\n";
  }
  return o.str();
}

} // namespace mesowall::compare
