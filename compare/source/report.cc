/// @file report.cc
/// @brief CSV reading, error tables, decomposition, plots and the report page.

#include "mesowall/compare/report.h"
#include "mesowall/compare/cauchy_born.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace mesowall::compare {

namespace {

const double nan_v = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

/// Minimal JSON scanner: finds `"key": <number>` pairs inside the object that follows
/// `"section"` (nested one level), enough for the per-model entries of summary.json.
/// Returns NaN if absent.
double json_number_in(const std::string& text, const std::string& section,
                      const std::vector<std::string>& keys) {
  std::size_t pos = text.find("\"" + section + "\"");
  if (pos == std::string::npos)
    return nan_v;
  pos = text.find('{', pos);
  if (pos == std::string::npos)
    return nan_v;
  // End of this object.
  int depth = 0;
  std::size_t end = pos;
  bool in_string = false;
  for (; end < text.size(); ++end) {
    const char ch = text[end];
    if (ch == '"' && (end == 0 || text[end - 1] != '\\'))
      in_string = !in_string;
    if (in_string)
      continue;
    if (ch == '{')
      ++depth;
    if (ch == '}' && --depth == 0)
      break;
  }
  const std::string obj = text.substr(pos, end - pos + 1);
  for (const auto& key : keys) {
    const std::size_t k = obj.find("\"" + key + "\"");
    if (k == std::string::npos)
      continue;
    std::size_t c = obj.find(':', k);
    if (c == std::string::npos)
      continue;
    ++c;
    while (c < obj.size() && std::isspace(static_cast<unsigned char>(obj[c])))
      ++c;
    char* e = nullptr;
    const double v = std::strtod(obj.c_str() + c, &e);
    if (e != obj.c_str() + c)
      return v;
  }
  return nan_v;
}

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

std::optional<Table> try_read(const fs::path& p) {
  if (!fs::exists(p))
    return std::nullopt;
  try {
    Table t = read_csv_table(p.string());
    if (t.rows.empty())
      return std::nullopt;
    return t;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

} // namespace

Table read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  Table t;
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ": empty file");
  t.columns = split_csv_line(line);
  while (std::getline(in, line)) {
    if (line.empty())
      continue;
    const auto cells = split_csv_line(line);
    if (cells.size() != t.columns.size())
      throw std::runtime_error(path + ": row with " + std::to_string(cells.size()) + " cells for " +
                               std::to_string(t.columns.size()) + " columns");
    std::vector<double> r;
    for (const auto& c : cells) {
      char* e = nullptr;
      const double v = std::strtod(c.c_str(), &e);
      r.push_back(e == c.c_str() ? nan_v : v);
    }
    t.add_row(r);
  }
  return t;
}

double error_goal(const Case& c, const std::string& model, const std::string& reference,
                  const std::string& quantity) {
  if (model == "fe")
    return reference == "thickwall" || (!c.is_tube() && reference == "membrane") ? 0.005 : 0.0;
  if (model != "dpd" || (reference != "membrane" && reference != "cauchy_born"))
    return 0.0;
  // wlc_pow is judged against its own Cauchy-Born membrane; its distance from the GOH membrane is
  // the model-form error, reported but not a goal (issue 4).
  if (reference == "membrane" && c.matrix.model == dpd::MatrixConfig::Model::wlc_pow)
    return 0.0;
  if (!c.is_tube())
    return quantity == "lambda_x" || quantity == "lambda_y" ? 0.02 : 0.0;
  if (c.fibres.layout == dpd::FibreConfig::Layout::four_fibre)
    return quantity == "outer_diameter_mm" ? 0.02 : quantity == "axial_force_mN" ? 0.05 : 0.0;
  return quantity == "lambda_theta" ? 0.01 : quantity == "lambda_z" ? 0.025 : 0.0;
}

std::vector<ErrorRow> case_errors(const Case& c, const std::map<std::string, Table>& tables) {
  std::vector<ErrorRow> out;
  const auto qs = compared_quantities(c);
  for (const std::string ref : {"membrane", "cauchy_born", "thickwall"}) {
    auto r = tables.find(ref);
    if (r == tables.end())
      continue;
    for (const auto& [model, t] : tables) {
      if (model == ref || (ref == "cauchy_born" && model != "dpd") ||
          (ref == "thickwall" && model != "fe"))
        continue;
      for (const auto& [q, by_range] : qs) {
        const double e =
            max_error(t, r->second, q, by_range ? ErrorNorm::range : ErrorNorm::relative);
        if (std::isfinite(e) || std::isinf(e))
          out.push_back({model, ref, q, e, by_range, error_goal(c, model, ref, q)});
      }
    }
  }
  return out;
}

std::vector<DecompositionRow> decompose_errors(const Case& c, const Table& dpd,
                                               const Table& cauchy_born, const Table& goh,
                                               const std::string& parameters) {
  std::vector<DecompositionRow> out;
  for (const auto& [q, by_range] : compared_quantities(c)) {
    const ErrorNorm n = by_range ? ErrorNorm::range : ErrorNorm::relative;
    DecompositionRow r;
    r.parameters = parameters;
    r.quantity = q;
    r.discretization = max_error(dpd, cauchy_born, q, n);
    r.model_form = max_error(cauchy_born, goh, q, n);
    r.total = max_error(dpd, goh, q, n);
    out.push_back(r);
  }
  return out;
}

ReportData collect_results(const std::string& dir, const std::vector<Case>& cases) {
  ReportData d;
  for (const auto& c : cases) {
    CaseReport cr;
    cr.name = c.name;
    cr.description = c.description;
    cr.wall_seconds = nan_v;
    cr.cpu_seconds = nan_v;
    const fs::path cd = fs::path(dir) / c.name;
    std::map<std::string, Table> tables;
    for (const std::string m : {"dpd", "membrane", "thickwall", "fe", "cauchy_born",
                                "dpd_calibrated", "cauchy_born_calibrated"})
      if (auto t = try_read(cd / (m + ".csv")))
        tables[m] = *t;
    std::map<std::string, Table> main_tables;
    for (const auto& [m, t] : tables)
      if (m.find("calibrated") == std::string::npos)
        main_tables[m] = t;
    cr.errors = case_errors(c, main_tables);
    if (tables.count("dpd") && tables.count("cauchy_born") && tables.count("membrane"))
      for (auto& r :
           decompose_errors(c, tables["dpd"], tables["cauchy_born"], tables["membrane"], "paper"))
        cr.decomposition.push_back(r);
    if (tables.count("dpd_calibrated") && tables.count("cauchy_born_calibrated") &&
        tables.count("membrane"))
      for (auto& r : decompose_errors(c, tables["dpd_calibrated"], tables["cauchy_born_calibrated"],
                                      tables["membrane"], "calibrated"))
        cr.decomposition.push_back(r);
    if (auto cal = try_read(cd / "calibration.csv")) {
      std::map<std::string, double> m;
      for (std::size_t i = 0; i < cal->columns.size(); ++i)
        m[cal->columns[i]] = cal->rows[0][i];
      cr.calibration = m;
    }
    // Times and sizes from summary.json.
    std::ifstream js((cd / "summary.json").string());
    if (js) {
      const std::string text((std::istreambuf_iterator<char>(js)),
                             std::istreambuf_iterator<char>());
      for (const auto& [m, t] : main_tables) {
        ModelRun run;
        run.model = m;
        run.wall_seconds = json_number_in(text, m, {"wall_seconds", "wall_time_s", "wall_s"});
        run.cpu_seconds = json_number_in(text, m, {"cpu_seconds"});
        const double n = json_number_in(text, m, {"n_particles", "particles", "n_dofs", "dofs"});
        run.size = std::isfinite(n) ? static_cast<long>(n) : 0;
        cr.runs.push_back(run);
      }
      double total = 0.0;
      bool any = false;
      for (const auto& r : cr.runs)
        if (std::isfinite(r.wall_seconds)) {
          total += r.wall_seconds;
          any = true;
        }
      cr.wall_seconds = any ? total : nan_v;
      double cpu = 0.0;
      bool any_cpu = false;
      for (const auto& r : cr.runs)
        if (std::isfinite(r.cpu_seconds)) {
          cpu += r.cpu_seconds;
          any_cpu = true;
        }
      cr.cpu_seconds = any_cpu ? cpu : nan_v;
      const std::size_t k = text.find("\"elapsed_seconds\"");
      if (k != std::string::npos) {
        const std::size_t colon = text.find(':', k);
        cr.elapsed_seconds = std::strtod(text.c_str() + colon + 1, nullptr);
      } else {
        cr.elapsed_seconds = nan_v;
      }
    } else {
      for (const auto& [m, t] : main_tables)
        cr.runs.push_back({m, nan_v, nan_v, 0});
    }
    d.cases.push_back(cr);
  }
  // Convergence studies written as CSV (ConvergenceStudy::to_table()).
  if (fs::exists(dir)) {
    // one scan: the study CSVs and the lists of their failed runs (write_study's _failed.txt)
    std::vector<fs::path> files, failed;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (!e.is_regular_file() || n.rfind("convergence_", 0) != 0)
        continue;
      if (e.path().extension() == ".csv")
        files.push_back(e.path());
      else if (n.size() > 11 && n.compare(n.size() - 11, 11, "_failed.txt") == 0)
        failed.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    std::sort(failed.begin(), failed.end());
    for (const auto& f : failed) {
      std::ifstream in(f);
      std::string line;
      while (std::getline(in, line))
        if (!line.empty())
          d.convergence_failures.push_back(line);
    }
    for (const auto& f : files) {
      auto t = try_read(f);
      if (!t || t->find("h_mm") < 0)
        continue;
      ConvergenceStudy st;
      st.name = f.stem().string().substr(std::string("convergence_").size());
      d.convergence_files.push_back(fs::relative(f, dir).string());
      const int ih = t->find("h_mm"), il = t->find("level"), iw = t->find("wall_s");
      int in = -1;
      for (std::size_t i = 0; i < t->columns.size(); ++i)
        if (t->columns[i].rfind("n_", 0) == 0) {
          in = static_cast<int>(i);
          st.size_label = t->columns[i].substr(2);
        }
      for (const auto& r : t->rows) {
        ConvergenceLevel l;
        l.level = il >= 0 ? static_cast<int>(r[il]) : 0;
        l.h = r[ih];
        l.n_unknowns = in >= 0 ? static_cast<long>(r[in]) : 0;
        l.wall_seconds = iw >= 0 ? r[iw] : 0.0;
        for (std::size_t i = 0; i < t->columns.size(); ++i)
          if (t->columns[i].rfind("error_", 0) == 0)
            l.errors[t->columns[i].substr(6)] = r[i];
        st.levels.push_back(l);
      }
      d.convergence.push_back(st);
    }
    std::vector<fs::path> wp;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".csv" &&
          e.path().filename().string().rfind("work_precision_", 0) == 0)
        wp.push_back(e.path());
    std::sort(wp.begin(), wp.end());
    for (const auto& f : wp)
      try {
        d.work_precision.emplace_back(
            f.stem().string().substr(std::string("work_precision_").size()),
            read_work_precision_csv(f.string()));
      } catch (const std::exception&) {
      }
  }
  return d;
}

std::string find_plot_script(const std::string& name) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MESOWALL_PLOTS"))
    candidates.emplace_back(env);
  for (fs::path p = fs::current_path();; p = p.parent_path()) {
    candidates.push_back(p / "compare" / "plots");
    if (p == p.parent_path())
      break;
  }
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    exe[n] = '\0';
    for (fs::path p = fs::path(exe).parent_path(); p != p.parent_path(); p = p.parent_path())
      candidates.push_back(p / "compare" / "plots");
  }
  candidates.push_back(fs::path(__FILE__).parent_path().parent_path() / "plots");
  for (const auto& c : candidates)
    if (fs::exists(c / name))
      return (c / name).string();
  return {};
}

bool make_plots(const std::string& dir) {
  const fs::path script = find_plot_script("plot_all.py");
  if (script.empty()) {
    std::cerr << "make_plots: compare/plots/plot_all.py not found (set MESOWALL_PLOTS)\n";
    return false;
  }
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd =
      python + " '" + script.string() + "' '" + dir + "' > '" + dir + "/plots.log' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "make_plots: '" << cmd << "' failed (exit " << rc << "), see " << dir
              << "/plots.log\n";
    return false;
  }
  return true;
}

namespace {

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

} // namespace

void write_report(const std::string& dir, const ReportData& data) {
  std::ostringstream s;
  s << "# " << data.title << "\n\n";
  for (const auto& n : data.notes)
    s << n << "\n\n";
  if (data.total_seconds > 0)
    s << "Total time (models, plots and this page): " << fmt(data.total_seconds, 3) << " s.\n\n";
  int n_goals = 0, n_pass = 0;
  for (const auto& c : data.cases)
    for (const auto& e : c.errors)
      if (e.tolerance > 0) {
        ++n_goals;
        n_pass += e.pass();
      }
  s << "Goals of issue 4 met: **" << n_pass << " of " << n_goals
    << "** (table \"Errors along the load path\").\n\n";
  s << "Contents: [times](#cases-and-times) · [errors](#errors-along-the-load-path) · "
       "[decomposition](#error-decomposition-spec-43) · [convergence](#convergence) · "
       "[work precision](#work-precision) · [figures](#figures)"
    << (data.peel_section.empty() ? "" : " · [peel](#peel-tests)") << "\n\n";

  // Times.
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
    int g = 0, p = 0;
    for (const auto& e : c.errors)
      if (e.tolerance > 0) {
        ++g;
        p += e.pass();
      }
    s << " | " << fmt(c.wall_seconds, 3) << " | " << fmt(c.cpu_seconds, 3) << " | "
      << fmt(c.elapsed_seconds, 3) << " | ";
    if (g)
      s << p << "/" << g;
    s << " |\n";
  }

  // Errors.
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

  // Decomposition.
  s << "\n## Error decomposition (SPEC §4.3)\n\n"
       "discretization = DPD vs its Cauchy-Born membrane; model form = Cauchy-Born vs GOH "
       "membrane (zero for neo_hookean); total = DPD vs GOH membrane. \"calibrated\": k_a and "
       "l_max/l0 fitted (SPEC §4.4, `compare::calibrate`) so that the Cauchy-Born membrane "
       "follows the GOH membrane.\n\n"
       "| case | parameters | quantity | discretization | model form | total |\n"
       "|---|---|---|---|---|---|\n";
  for (const auto& c : data.cases)
    for (const auto& r : c.decomposition)
      s << "| " << c.name << " | " << r.parameters << " | " << r.quantity << " | "
        << fmt(r.discretization, 3, true) << " | " << fmt(r.model_form, 3, true) << " | "
        << fmt(r.total, 3, true) << " |\n";

  // Calibration.
  bool any_cal = false;
  for (const auto& c : data.cases)
    any_cal = any_cal || c.calibration.has_value();
  if (any_cal) {
    s << "\n## Calibration of wlc_pow (SPEC §4.4)\n\n| case | k_a (kPa) | l_max/l0 | max "
         "error CB vs GOH | rms |\n|---|---|---|---|---|\n";
    for (const auto& c : data.cases) {
      if (!c.calibration)
        continue;
      auto g = [&](const char* k) {
        auto it = c.calibration->find(k);
        return it == c.calibration->end() ? nan_v : it->second;
      };
      s << "| " << c.name << " | " << fmt(g("k_a_initial"), 4) << " → " << fmt(g("k_a"), 4) << " | "
        << fmt(g("l_max_ratio_initial"), 4) << " → " << fmt(g("l_max_ratio"), 4) << " | "
        << fmt(g("error_initial"), 3, true) << " → " << fmt(g("error_calibrated"), 3, true) << " | "
        << fmt(g("rms_initial"), 3, true) << " → " << fmt(g("rms_calibrated"), 3, true) << " |\n";
    }
  }

  // Convergence.
  s << "\n## Convergence\n\n";
  if (data.convergence.empty()) {
    s << "No refinement study in this folder (`mesowall verify` without --quick, or `mesowall "
         "convergence CASE.prm`, writes them).\n";
  } else {
    s << "Max error along the load path per level; order p of error ≈ C h^p fitted by least "
         "squares over the levels (h: DPD matrix edge length, FE cell size through the wall). "
         "DPD against its continuum limit (GOH membrane for neo_hookean, Cauchy-Born for "
         "wlc_pow), FE against the thick wall (sheet: the membrane).\n\n"
         "| study | quantity | levels | unknowns | finest error | order p | R² |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const auto& st : data.convergence)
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

  // Work precision.
  s << "\n## Work precision\n\n";
  if (data.work_precision.empty()) {
    s << "No work-precision data in this folder (`mesowall verify` without --quick writes "
         "them).\n";
  } else {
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

  // Peel.
  if (!data.peel_section.empty())
    s << "\n## Peel tests\n\n" << data.peel_section << "\n";

  // Figures of the cases.
  s << "\n## Figures\n\nPer case: the paper-style figure (DPD points over the continuum curves) "
       "and the difference of each model to the GOH membrane.\n\n";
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

  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "report.md").string(), tmp = path + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o)
      throw std::runtime_error("cannot write " + tmp);
    o << s.str();
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

} // namespace mesowall::compare
