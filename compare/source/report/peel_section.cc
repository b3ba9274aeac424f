/// @file peel_section.cc
/// @brief The peel section of the report, from the peel cases' summary.json (nlohmann).

#include "mesowall/compare/report/peel_section.h"

#include "mesowall/compare/report/report.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

std::string fmt(double x, int precision = 4) {
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

/// The top-level numbers of a peel case's summary.json (the ensemble's, not the per-seed
/// values of its "runs" array).
std::map<std::string, double> read_numbers(const fs::path& path) {
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  std::map<std::string, double> m;
  for (const auto& [key, value] : j.items())
    if (value.is_number())
      m.emplace(key, value.get<double>());
  return m;
}

using Numbers = std::map<std::string, double>;
/// The summaries of the cases that ran, per figure.
using ByFigure = std::map<std::string, std::vector<Numbers>>;

/// The table of every variant (a case whose folder has no summary.json is listed as not run).
ByFigure variant_table(std::ostream& md, const std::string& dir,
                       const std::vector<PeelCase>& cases) {
  md << "Ensemble-mean steady peel force per width (middle 60 % of the delamination range), its "
        "seed-to-seed standard deviation, and the energy-balance value G/2 of a T-peel with "
        "inextensible arms (G = broken-bond energy per area).\n\n";
  md << "| figure | variant | case | seeds | steady force (mN/mm) | SD | G/2 (mN/mm) | "
        "force / (G/2) | audit error | ensemble time (s) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  ByFigure by;
  for (const auto& c : cases) {
    const fs::path s = fs::path(dir) / c.name / "summary.json";
    std::string figs;
    for (const auto& fg : c.figures)
      figs += (figs.empty() ? "" : ", ") + fg;
    if (!fs::exists(s)) {
      md << "| " << figs << " | " << c.label << " | " << c.name << " | not run | | | | | | |\n";
      continue;
    }
    auto n = read_numbers(s);
    for (const auto& fg : c.figures)
      by[fg].push_back(n);
    md << "| " << figs << " | " << c.label << " | " << c.name << " | " << n["n_seeds"] << " | "
       << fmt(n["steady_force_mN_per_mm"]) << " | " << fmt(n["steady_force_sd_mN_per_mm"], 2)
       << " | " << fmt(n["energy_balance_force_mN_per_mm"]) << " | "
       << fmt(n["steady_force_mN_per_mm"] / n["energy_balance_force_mN_per_mm"], 3) << " | "
       << fmt(100 * n["max_audit_error"], 2) << " % | " << fmt(n["ensemble_wall_seconds"], 3)
       << " |\n";
  }
  return by;
}

/// One claim of a figure: the variant for which is_first(x, y) holds (x over y) must have the
/// larger ensemble-mean steady force.
void claim(std::ostream& md, const ByFigure& by, const std::string& fig, const std::string& what,
           const std::function<bool(const Numbers&, const Numbers&)>& is_first) {
  auto it = by.find(fig);
  if (it == by.end() || it->second.size() < 2) {
    md << "- " << what << ": not run\n";
    return;
  }
  const Numbers* hi = nullptr;
  const Numbers* lo = nullptr;
  for (const auto& n : it->second)
    for (const auto& n2 : it->second)
      if (&n != &n2 && is_first(n, n2)) {
        hi = &n;
        lo = &n2;
      }
  if (!hi) {
    md << "- " << what << ": variants not found in " << fig << "\n";
    return;
  }
  const double a = hi->at("steady_force_mN_per_mm"), b = lo->at("steady_force_mN_per_mm");
  md << "- " << what << ": " << fmt(a) << " vs " << fmt(b) << " mN/mm -> "
     << (a > b ? "**holds**" : "**does not hold**") << " (" << fig << ")\n";
}

void claims(std::ostream& md, const ByFigure& by) {
  md << "\nClaims of the paper, on the ensemble means:\n\n";
  claim(md, by, "fig7", "30 deg peel force exceeds the 60 deg one",
        [](const auto& x, const auto& y) { return x.at("alpha_deg") < y.at("alpha_deg"); });
  claim(md, by, "fig8a", "doubling mean k_mm raises the peel force",
        [](const auto& x, const auto& y) { return x.at("k_mm_mean") > y.at("k_mm_mean"); });
  claim(md, by, "fig8b", "l_crit SD 100% gives a slightly higher mean force than SD 25% (paper)",
        [](const auto& x, const auto& y) { return x.at("l_crit_sd") > y.at("l_crit_sd"); });
  md << "\n";
}

/// The figure plots (all variants of a figure in one PNG) and the first case's snapshot strip.
void figures(std::ostream& md, const std::string& dir, const std::vector<PeelCase>& cases,
             const ByFigure& by) {
  for (const auto& [fig, v] : by) {
    const std::string png = "peel_" + fig + ".png";
    if (fs::exists(fs::path(dir) / png))
      md << "![" << fig << "](" << png << ")\n\n";
  }
  for (const auto& c : cases)
    if (fs::exists(fs::path(dir) / c.name / "peel_strip.png")) {
      md << "![snapshots " << c.name << "](" << c.name << "/peel_strip.png)\n\n";
      break;
    }
}

} // namespace

std::string peel_report_section(const std::string& dir, const std::vector<PeelCase>& cases) {
  std::ostringstream md;
  // no heading: the report writes "## Peel tests" above this section
  if (cases.empty())
    return "No peel case.\n";
  run_plot_script("plot_peel.py", {"figures", dir}, (fs::path(dir) / "plots_peel.log").string());
  const ByFigure by = variant_table(md, dir, cases);
  claims(md, by);
  figures(md, dir, cases, by);
  return md.str();
}

} // namespace mesowall::compare
