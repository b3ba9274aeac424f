/// @file page.cc
/// @brief The report page DIR/report.md, one function per section.

#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/report/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int prec = 3, bool percent = false) {
  if (!std::isfinite(v))
    return "–";
  std::ostringstream s;
  if (percent)
    s << std::fixed << std::setprecision(prec) << 100.0 * v << " %";
  else
    s << std::setprecision(prec) << v;
  return s.str();
}

/// Markdown image lines of the PNGs directly in `folder` (relative to dir) whose name starts with
/// `prefix`.
std::string images(const fs::path& dir, const std::string& folder, const std::string& prefix) {
  std::vector<std::string> names;
  const fs::path f = dir / folder;
  if (fs::is_directory(f))
    for (const auto& e : fs::directory_iterator(f))
      if (e.is_regular_file() && e.path().extension() == ".png" &&
          e.path().filename().string().rfind(prefix, 0) == 0)
        names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::ostringstream s;
  for (const auto& n : names)
    s << "![" << fs::path(n).stem().string() << "]("
      << (folder.empty() ? n : (fs::path(folder) / n).string()) << ")\n\n";
  return s.str();
}

std::string pass_mark(const ErrorRow& e) {
  if (e.tolerance <= 0)
    return "";
  return e.pass() ? "pass" : "**FAIL**";
}

void header(std::ostream& s, const ReportData& data) {
  s << "# " << data.title << "\n\n";
  for (const auto& n : data.notes)
    s << n << "\n\n";
  if (data.total_seconds > 0)
    s << "Total time (models, plots and this page): " << fmt(data.total_seconds, 3) << " s.\n\n";
  int n_goals = 0, n_pass = 0;
  for (const auto& c : data.cases) {
    const auto [p, g] = goals_met(c);
    n_pass += p;
    n_goals += g;
  }
  s << "Accuracy goals met: **" << n_pass << " of " << n_goals
    << "** (table \"Errors along the load path\").\n\n";
  s << "Contents: [times](#cases-and-times) · [errors](#errors-along-the-load-path) · "
       "[decomposition](#error-decomposition-conventions-43) · [convergence](#convergence) · "
       "[work precision](#work-precision) · [figures](#figures)"
    << (data.peel_section.empty() ? "" : " · [peel](#peel-tests)") << "\n\n";
}

void times_section(std::ostream& s, const ReportData& data) {
  s << "## Cases and times\n\n"
       "Model wall times in s (particles or DoFs); *reused* = same inputs as another case, run "
       "once. \"models s\" is the sum of the case's own runs, \"elapsed s\" the time from its "
       "first model start to its outputs (models of different cases run concurrently).\n\n"
       "\"cpu s\" is the CPU time of the case's runs: what they cost on an idle core, "
       "independent of the load of the machine.\n\n"
       "| case | models (wall time s, particles/DoFs) | models s | cpu s | elapsed s | goals met "
       "|\n"
       "|---|---|---|---|---|---|\n";
  for (const auto& c : data.cases) {
    s << "| " << c.name << " | ";
    for (std::size_t i = 0; i < c.runs.size(); ++i) {
      const auto& r = c.runs[i];
      s << (i ? ", " : "") << r.model << " " << fmt(r.wall_seconds, 3);
      if (r.size > 0)
        s << " (" << r.size << ")";
    }
    const auto [p, g] = goals_met(c);
    s << " | " << fmt(c.wall_seconds, 3) << " | " << fmt(c.cpu_seconds, 3) << " | "
      << fmt(c.elapsed_seconds, 3) << " | ";
    if (g)
      s << p << "/" << g;
    s << " |\n";
  }
}

void errors_section(std::ostream& s, const ReportData& data) {
  s << "\n## Errors along the load path\n\nMax over the load path of |model − reference| / "
       "|reference| (\"(range)\": / range of the reference along the path, for forces that pass "
       "through zero). Goals: DPD at the paper's resolution against the membrane (GOH, and its "
       "own Cauchy-Born limit): two-fibre tube λθ ≤ 1 %, λz ≤ 2.5 %; sheet ≤ 2 %; four-fibre "
       "outer diameter ≤ 2 %, axial force ≤ 5 % of range. FE against the thick wall (sheet: "
       "the membrane, exact there) ≤ 0.5 %.\n\n"
       "| case | model | reference | quantity | max error | goal | |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto& c : data.cases)
    for (const auto& e : c.errors)
      s << "| " << c.name << " | " << e.model << " | " << e.reference << " | " << e.quantity
        << (e.by_range ? " (range)" : "") << " | " << fmt(e.max_error, 3, true) << " | "
        << (e.tolerance > 0 ? "≤ " + fmt(e.tolerance, 2, true) : "") << " | " << pass_mark(e)
        << " |\n";
}

void decomposition_section(std::ostream& s, const ReportData& data) {
  s << "\n## Error decomposition (conventions §4.3)\n\n"
       "discretization = DPD vs its Cauchy-Born membrane; model form = Cauchy-Born vs GOH "
       "membrane (zero for neo_hookean); total = DPD vs GOH membrane. \"calibrated\": k_a and "
       "l_max/l0 fitted (conventions §4.4, `compare::calibrate`) so that the Cauchy-Born membrane "
       "follows the GOH membrane.\n\n"
       "| case | parameters | quantity | discretization | model form | total |\n"
       "|---|---|---|---|---|---|\n";
  for (const auto& c : data.cases)
    for (const auto& r : c.decomposition)
      s << "| " << c.name << " | " << r.parameters << " | " << r.quantity << " | "
        << fmt(r.discretization, 3, true) << " | " << fmt(r.model_form, 3, true) << " | "
        << fmt(r.total, 3, true) << " |\n";
}

void calibration_section(std::ostream& s, const ReportData& data) {
  if (std::none_of(data.cases.begin(), data.cases.end(),
                   [](const CaseReport& c) { return c.calibration.has_value(); }))
    return;
  s << "\n## Calibration of wlc_pow (conventions §4.4)\n\n| case | k_a (kPa) | l_max/l0 | max "
       "error CB vs GOH | rms |\n|---|---|---|---|---|\n";
  for (const auto& c : data.cases) {
    if (!c.calibration)
      continue;
    auto g = [&](const char* k) {
      auto it = c.calibration->find(k);
      return it == c.calibration->end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    };
    s << "| " << c.name << " | " << fmt(g("k_a_initial"), 4) << " → " << fmt(g("k_a"), 4) << " | "
      << fmt(g("l_max_ratio_initial"), 4) << " → " << fmt(g("l_max_ratio"), 4) << " | "
      << fmt(g("error_initial"), 3, true) << " → " << fmt(g("error_calibrated"), 3, true) << " | "
      << fmt(g("rms_initial"), 3, true) << " → " << fmt(g("rms_calibrated"), 3, true) << " |\n";
  }
}

void convergence_table(std::ostream& s, const std::vector<ConvergenceStudy>& studies) {
  s << "Max error along the load path per level; order p of error ≈ C h^p fitted by least "
       "squares over the levels (h: DPD matrix edge length, FE cell size through the wall). "
       "DPD against its continuum limit (GOH membrane for neo_hookean, Cauchy-Born for "
       "wlc_pow), FE against the thick wall (sheet: the membrane).\n\n"
       "| study | quantity | levels | unknowns | finest error | order p | R² |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto& st : studies)
    for (const auto& q : st.quantities()) {
      s << "| " << st.name << " | " << q << " | " << st.levels.size() << " | "
        << st.levels.front().n_unknowns << "–" << st.levels.back().n_unknowns << " | "
        << fmt(st.levels.back().errors.at(q), 3, true) << " | ";
      try {
        const OrderFit f = st.fit(q);
        s << fmt(f.order, 3) << " | " << fmt(f.r_squared, 3) << " |\n";
      } catch (const std::exception&) {
        s << "– | – |\n";
      }
    }
  s << "\n";
}

void convergence_section(std::ostream& s, const std::string& dir, const ReportData& data) {
  s << "\n## Convergence\n\n";
  if (data.convergence.empty()) {
    s << "No refinement study in this folder (`mesowall verify` without --quick, or `mesowall "
         "convergence CASE.prm`, writes them).\n";
    return;
  }
  convergence_table(s, data.convergence);
  if (!data.convergence_failures.empty()) {
    s << "Study runs that failed and are left out of the fits:\n\n";
    for (const auto& f : data.convergence_failures)
      s << "- " << f << "\n";
    s << "\n";
  }
  for (const auto& st : data.convergence)
    s << "```\n" << st.text_table() << "```\n\n";
  s << images(dir, "", "convergence_");
}

void work_precision_section(std::ostream& s, const std::string& dir, const ReportData& data) {
  s << "\n## Work precision\n\n";
  if (data.work_precision.empty()) {
    s << "No work-precision data in this folder (`mesowall verify` without --quick writes "
         "them).\n";
    return;
  }
  s << "What accuracy costs in time: max error (over the compared quantities, along the "
       "load path) against the run's CPU time (= its wall time on an idle core; every model "
       "run is single-threaded). DPD: particle-count levels and force-residual "
       "tolerances (at the paper's resolution); FE: refinement levels with Q1 and Q2 "
       "elements. One figure per case family.\n\n"
       "| case | series | parameter | unknowns | wall s | cpu s | max error |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto& [name, pts] : data.work_precision)
    for (const auto& p : pts)
      s << "| " << name << " | " << p.series << " | " << p.parameter << " = " << p.value << " | "
        << p.n_unknowns << " | " << fmt(p.wall_seconds, 3) << " | " << fmt(p.cpu_seconds, 3)
        << " | " << fmt(p.error, 3, true) << " |\n";
  s << "\n" << images(dir, "", "work_precision_");
}

void figures_section(std::ostream& s, const std::string& dir, const ReportData& data) {
  s << "\n## Figures\n\nPer case: the paper-style figure (DPD points over the continuum curves), "
       "the difference of each model to the GOH membrane, and the deformed DPD and FE walls at "
       "the last load on one colour scale (walls.png).\n\n";
  bool any = false;
  for (const auto& c : data.cases) {
    const std::string imgs = images(dir, c.name, "");
    if (imgs.empty())
      continue;
    any = true;
    s << "### " << c.name << "\n\n" << imgs;
  }
  if (!any)
    s << "(no figures: run /usr/bin/python3 compare/plots/plot_all.py " << dir << ")\n";
}

} // namespace

std::pair<int, int> goals_met(const CaseReport& c) {
  int n_goals = 0, n_pass = 0;
  for (const auto& e : c.errors)
    if (e.tolerance > 0) {
      ++n_goals;
      n_pass += e.pass();
    }
  return {n_pass, n_goals};
}

std::string report_page(const std::string& dir, const ReportData& data) {
  std::ostringstream s;
  header(s, data);
  times_section(s, data);
  errors_section(s, data);
  decomposition_section(s, data);
  calibration_section(s, data);
  convergence_section(s, dir, data);
  work_precision_section(s, dir, data);
  if (!data.peel_section.empty())
    s << "\n## Peel tests\n\n" << data.peel_section << "\n";
  figures_section(s, dir, data);
  return s.str();
}

void write_report(const std::string& dir, const ReportData& data) {
  fs::create_directories(dir);
  write_file_atomically((fs::path(dir) / "report.md").string(), report_page(dir, data));
}

} // namespace mesowall::compare
