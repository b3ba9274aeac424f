/// @file patterns.cc
/// @brief CaseError and the unit-aware QuantityPattern of the case-file entries.

#include "mesowall/compare/parameters/patterns.h"

#include "mesowall/common/text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace mesowall::compare {

namespace {

using Dim = QuantityPattern::Dimension;
namespace P = dealii::Patterns;

/// Units of each dimension: name -> factor to the conventions §1 unit.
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

std::string default_unit_of(Dim d) {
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
    s += " in " + unit_list(dim_) + " (default unit " + default_unit_of(dim_) + ")";
  s += " range " + std::string(min_inclusive_ ? "[" : "(") + fmt(min_) + ", " +
       (max_ == std::numeric_limits<double>::max() ? "inf)" : fmt(max_) + "]");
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
  // Range checks are done in the value as written converted to the conventions §1 unit.
  const double y = x * factor;
  const bool below = min_inclusive_ ? y < min_ : y <= min_;
  if (below || y > max_) {
    std::string range;
    if (max_ == std::numeric_limits<double>::max())
      range = std::string(min_inclusive_ ? ">= " : "> ") + fmt(min_);
    else
      range = "between " + fmt(min_) + " and " + fmt(max_);
    return "out of range: must be " + range +
           (dim_ == Dim::none ? "" : " " + default_unit_of(dim_));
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

std::string project_unit(QuantityPattern::Dimension d) {
  return d == Dim::pressure_or_force ? "" : default_unit_of(d);
}

bool is_force_unit(const std::string& unit) {
  return unit == "mN" || unit == "N" || unit == "uN" || unit == "µN";
}

} // namespace mesowall::compare
