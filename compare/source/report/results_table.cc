/// @file results_table.cc
/// @brief The short results table (per case the worst error of the DPD and of the FE against
/// their goals) and its place between two markers of a markdown file (the README).

#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/report/report.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace {

/// "0.26 %" (errors) or "2.5 %" (goals).
std::string percent(double v, bool goal = false) {
  std::ostringstream s;
  if (goal)
    s << std::setprecision(3) << 100.0 * v << " %";
  else
    s << std::fixed << std::setprecision(2) << 100.0 * v << " %";
  return s.str();
}

/// The short name of a compared quantity.
std::string symbol(const std::string& q) {
  static const std::map<std::string, std::string> names = {
      {"lambda_theta", "λθ"},   {"lambda_z", "λz"}, {"lambda_x", "λx"},
      {"lambda_y", "λy"},       {"outer_diameter_mm", "OD"},
      {"axial_force_mN", "axial force"}};
  const auto it = names.find(q);
  return it == names.end() ? q : it->second;
}

/// "λθ 0.26 % (1 %)"; a missed goal in bold.
std::string measured(const ErrorRow& e) {
  const std::string v = percent(e.max_error);
  return symbol(e.quantity) + " " + (e.pass() ? v : "**" + v + "**") + " (" +
         percent(e.tolerance, true) + ")";
}

/// The DPD's rows with a goal against its continuum limit: the GOH membrane, else (wlc_pow,
/// whose distance from the GOH membrane is model form) its Cauchy-Born membrane.
std::pair<std::string, std::vector<const ErrorRow*>> dpd_goal_rows(const CaseReport& c) {
  for (const std::string ref : {"membrane", "cauchy_born"}) {
    std::vector<const ErrorRow*> rows;
    for (const auto& e : c.errors)
      if (e.model == "dpd" && e.reference == ref && e.tolerance > 0)
        rows.push_back(&e);
    if (!rows.empty())
      return {ref, rows};
  }
  return {"–", {}};
}

/// The FE's row with a goal that is closest to (or furthest over) its goal.
const ErrorRow* worst_fe_row(const CaseReport& c) {
  const ErrorRow* worst = nullptr;
  for (const auto& e : c.errors)
    if (e.model == "fe" && e.tolerance > 0 &&
        (!worst || e.max_error / e.tolerance > worst->max_error / worst->tolerance))
      worst = &e;
  return worst;
}

std::string dpd_cell(const std::vector<const ErrorRow*>& rows) {
  std::string s;
  for (const ErrorRow* e : rows)
    s += (s.empty() ? "" : ", ") + measured(*e);
  return s.empty() ? "–" : s;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Offsets of the end of the begin marker and of the start of the end marker.
std::pair<std::size_t, std::size_t> marked_section(const std::string& path,
                                                   const std::string& text) {
  const std::string b = results_begin_marker, e = results_end_marker;
  const std::size_t i = text.find(b), j = text.find(e);
  auto fail = [&](const std::string& why) {
    return std::runtime_error(path + ": " + why + " (the results table goes between the lines " +
                              b + " and " + e + ")");
  };
  if (i == std::string::npos)
    throw fail("no " + b);
  if (j == std::string::npos)
    throw fail("no " + e);
  if (text.find(b, i + 1) != std::string::npos || text.find(e, j + 1) != std::string::npos)
    throw fail("a marker stands more than once");
  if (j < i)
    throw fail(e + " comes before " + b);
  return {i + b.size(), j};
}

} // namespace

std::string results_table(const ReportData& data) {
  std::ostringstream s;
  s << "| case | DPD against | DPD error (goal) | FE, largest error against its goal | goals "
       "met | CPU s |\n|---|---|---|---|---|---|\n";
  int n_goals = 0, n_pass = 0;
  for (const auto& c : data.cases) {
    const auto [p, g] = goals_met(c);
    n_goals += g;
    n_pass += p;
    const auto [reference, rows] = dpd_goal_rows(c);
    const ErrorRow* fe = worst_fe_row(c);
    s << "| " << c.name << " | " << reference << " | " << dpd_cell(rows) << " | "
      << (fe ? measured(*fe) + " vs " + fe->reference : "–") << " | "
      << (g ? std::to_string(p) + "/" + std::to_string(g) : "–") << " | ";
    if (std::isfinite(c.cpu_seconds))
      s << std::fixed << std::setprecision(1) << c.cpu_seconds << std::defaultfloat;
    else
      s << "–";
    s << " |\n";
  }
  s << "\nGoals met: " << n_pass << " of " << n_goals << " (errors: max over the load path, "
    << "relative; axial force relative to its range).\n";
  return s.str();
}

void check_marked_section(const std::string& path) {
  marked_section(path, read_file(path));
}

void update_marked_section(const std::string& path, const std::string& text) {
  const std::string old = read_file(path);
  const auto [from, to] = marked_section(path, old);
  write_file_atomically(path, old.substr(0, from) + "\n" + text + old.substr(to));
}

} // namespace mesowall::compare
