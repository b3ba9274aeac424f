/// @file collect.cc
/// @brief What the report shows, from the in-memory case runs and the study files in DIR.

#include "mesowall/compare/report/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

const double nan_v = std::numeric_limits<double>::quiet_NaN();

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

/// The tables of the runs that have rows, by model name.
std::map<std::string, Table> model_tables(const CaseRun& run) {
  std::map<std::string, Table> tables;
  for (const auto& r : run.runs)
    if (!r.table.rows.empty())
      tables[to_string(r.model)] = r.table;
  return tables;
}

/// Wall and CPU time and size of each model with a table; a reused run cost this case nothing.
std::vector<ModelRun> model_runs(const CaseRun& run, const std::map<std::string, Table>& tables) {
  std::vector<ModelRun> out;
  for (const auto& [m, t] : tables) {
    const ModelResult& r = *run.find(model_from_string(m));
    const bool reused = !r.reused_from.empty();
    out.push_back({m, reused ? 0.0 : r.wall_seconds, reused ? 0.0 : r.cpu_seconds,
                   r.n_particles ? r.n_particles : r.n_dofs});
  }
  return out;
}

/// Sum of the finite values of `field` over the runs; NaN if none is finite.
double sum_finite(const std::vector<ModelRun>& runs, double ModelRun::*field) {
  double total = 0.0;
  bool any = false;
  for (const auto& r : runs)
    if (std::isfinite(r.*field)) {
      total += r.*field;
      any = true;
    }
  return any ? total : nan_v;
}

/// What `mesowall calibrate` left in the case folder: the calibrated rows of the decomposition
/// and the calibration.
void add_calibration(const fs::path& folder, const Case& c, const Table* goh, CaseReport& cr) {
  auto dpd = try_read(folder / "dpd_calibrated.csv");
  auto cb = try_read(folder / "cauchy_born_calibrated.csv");
  if (dpd && cb && goh)
    for (auto& r : decompose_errors(c, *dpd, *cb, *goh, "calibrated"))
      cr.decomposition.push_back(r);
  if (auto cal = try_read(folder / "calibration.csv")) {
    std::map<std::string, double> m;
    for (std::size_t i = 0; i < cal->columns.size(); ++i)
      m[cal->columns[i]] = cal->rows[0][i];
    cr.calibration = m;
  }
}

/// The lines of the study runs that failed (write_study's convergence_*_failed.txt).
std::vector<std::string> read_failure_lists(const std::vector<fs::path>& files) {
  std::vector<std::string> lines;
  for (const auto& f : files) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);)
      if (!line.empty())
        lines.push_back(line);
  }
  return lines;
}

/// A convergence study CSV (ConvergenceStudy::to_table()); nullopt if it is not one.
std::optional<ConvergenceStudy> read_convergence_csv(const fs::path& f) {
  auto t = try_read(f);
  if (!t || t->find("h_mm") < 0)
    return std::nullopt;
  ConvergenceStudy st;
  st.name = f.stem().string().substr(std::string("convergence_").size());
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
  return st;
}

/// The convergence studies below DIR and the failures listed beside them.
void add_convergence_studies(const std::string& dir, ReportData& d) {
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
  d.convergence_failures = read_failure_lists(failed);
  for (const auto& f : files)
    if (auto st = read_convergence_csv(f)) {
      d.convergence_files.push_back(fs::relative(f, dir).string());
      d.convergence.push_back(std::move(*st));
    }
}

/// The work-precision points of DIR/work_precision_<case>.csv.
void add_work_precision(const std::string& dir, ReportData& d) {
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

} // namespace

CaseReport case_report(const std::string& dir, const CaseRun& run) {
  const Case& c = run.c;
  CaseReport cr;
  cr.name = c.name;
  cr.description = c.description;
  const std::map<std::string, Table> tables = model_tables(run);
  cr.errors = case_errors(c, tables);
  const auto goh = tables.find("membrane");
  const Table* goh_table = goh == tables.end() ? nullptr : &goh->second;
  if (tables.count("dpd") && tables.count("cauchy_born") && goh_table)
    cr.decomposition = decompose_errors(c, tables.at("dpd"), tables.at("cauchy_born"),
                                        *goh_table, "paper");
  add_calibration(fs::path(dir) / c.name, c, goh_table, cr);
  cr.runs = model_runs(run, tables);
  cr.wall_seconds = sum_finite(cr.runs, &ModelRun::wall_seconds);
  cr.cpu_seconds = sum_finite(cr.runs, &ModelRun::cpu_seconds);
  cr.elapsed_seconds = run.runs.empty() ? nan_v : run.elapsed_seconds;
  return cr;
}

ReportData collect_results(const std::string& dir, const std::vector<CaseRun>& runs) {
  ReportData d;
  for (const auto& run : runs)
    d.cases.push_back(case_report(dir, run));
  if (fs::exists(dir)) {
    add_convergence_studies(dir, d);
    add_work_precision(dir, d);
  }
  return d;
}

} // namespace mesowall::compare
