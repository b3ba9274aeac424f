/// @file peel_case.cc
/// @brief Peel case files: the entries of parameters/peel_parameters.h read by the case-file
/// machinery (ParameterFile), the run of one case and the report section.

#include "mesowall/compare/peel_case.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/compare/parameters/parameter_file.h"
#include "mesowall/compare/parameters/peel_parameters.h"
#include "mesowall/compare/report.h"
#include "mesowall/compare/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string fmt(double x, int precision = 4) {
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

void peel_schema(parameters::Entries& e) {
  PeelCase scratch;
  parameters::entries_of(e, scratch);
}

/// The strip, the mesh and the interface's spread are physically meaningful.
void check_peel_case(const PeelCase& c, const parameters::ParameterFile& f) {
  if (!f.is_set("name"))
    throw CaseError(f.file(), 0, "name", "missing (every peel case names its output folder)", "");
  if (c.name.empty())
    throw f.error("name", "must be a non-empty name without spaces or slashes");
  if (!f.is_set("label"))
    throw CaseError(f.file(), 0, "label", "missing (the variant's name in the figure legend)", "");
  const auto& pc = c.config;
  if (pc.precrack_length >= pc.length)
    throw f.error("geometry/precrack length",
                  "must be shorter than the strip length " + fmt(pc.length) + " mm");
  if (pc.l0 > 0.5 * std::min(pc.width, pc.length))
    throw f.error("geometry/l0", "too coarse: needs at least two edges across width and length");
  if (pc.l_crit_sd > 0.0 && pc.l_crit_mean / pc.l_crit_sd < 0.2)
    throw f.error("interface/l_crit sd",
                  "more than 5 times the mean: the truncated normal is mostly resampling");
  if (pc.k_mm_sd > 0.0 && pc.k_mm_mean / pc.k_mm_sd < 0.2)
    throw f.error("interface/k_mm sd", "more than 5 times the mean");
}

} // namespace

PeelCase::PeelCase() {
  parameters::apply_defaults([this](parameters::Entries& e) { parameters::entries_of(e, *this); });
}

bool is_peel_case_file(const std::string& path) {
  return fs::path(path).extension() == ".prm" && case_file_kind(path) == CaseKind::peel;
}

PeelCase parse_peel_case_string(const std::string& text, const std::string& file) {
  parameters::ParameterFile f(peel_schema);
  f.parse(text, file);
  PeelCase c;
  f.read([&c](parameters::Entries& e) { parameters::entries_of(e, c); });
  c.file = file;
  check_peel_case(c, f);
  if (c.description.empty())
    c.description = c.label;
  c.config.name = c.name;
  return c;
}

PeelCase parse_peel_case_file(const std::string& path) {
  return parse_peel_case_string(read_case_text(path), path);
}

std::string peel_case_template() {
  return parameters::template_text(
      peel_schema, "mesowall peel case (delamination, paper figures 6-8, table 4): every entry at\n"
                   "its default; units: mm, kPa, mN, deg unless written after the number");
}

std::vector<PeelCase> all_peel_cases(const std::string& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& f : fs::directory_iterator(dir))
      if (is_peel_case_file(f.path().string()))
        files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<PeelCase> out;
  for (const auto& f : files)
    out.push_back(parse_peel_case_file(f.string()));
  return out;
}

double steady_peel_force(const mesowall::Table& table) {
  const auto a = table.column("delamination_length_mm");
  if (a.empty())
    throw std::runtime_error("steady_peel_force: empty table");
  const double lo = *std::min_element(a.begin(), a.end());
  const double hi = *std::max_element(a.begin(), a.end());
  return dpd::mean_peel_force(table, lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo));
}

namespace {

int run_plot_script(const std::vector<std::string>& args, const std::string& log) {
  const fs::path script = find_plot_script("plot_peel.py");
  if (script.empty())
    return -1;
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = python + " '" + script.string() + "'";
  for (const auto& a : args)
    cmd += " '" + a + "'";
  cmd += " > '" + log + "' 2>&1";
  return std::system(cmd.c_str());
}

/// Minimal reader of the flat numbers of our own summary.json ("key": number).
std::map<std::string, double> read_numbers(const std::string& path) {
  std::map<std::string, double> m;
  std::ifstream in(path);
  std::string l;
  while (std::getline(in, l)) {
    const auto k0 = l.find('"');
    if (k0 == std::string::npos)
      continue;
    const auto k1 = l.find('"', k0 + 1);
    const auto colon = l.find(':', k1);
    if (k1 == std::string::npos || colon == std::string::npos)
      continue;
    const std::string v = trim(l.substr(colon + 1));
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    // the first occurrence wins: the ensemble's keys come before the per-seed "runs" array,
    // which repeats some of them (steady_force_mN_per_mm)
    if (end != v.c_str())
      m.emplace(l.substr(k0 + 1, k1 - k0 - 1), x);
  }
  return m;
}

} // namespace

PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& o) {
  PeelCaseRun out;
  dpd::PeelConfig cfg = c.config;
  if (o.quick) {
    // the quick form: the paper's resolution, drive and interface on a 5 x 5 mm patch, 2 seeds,
    // the first 2 mm of grip travel; ~5 % of the particle-steps of one full seed per seed (the
    // force level is that of the full patch within ~3 %, the 30/60 deg order is not: docs/peel.md)
    cfg.seeds.resize(std::min<std::size_t>(quick_peel_seeds, cfg.seeds.size()));
    cfg.width = std::min(cfg.width, quick_peel_width);
    cfg.length = std::min(cfg.length, quick_peel_length);
    cfg.end_displacement = std::min(cfg.length - cfg.precrack_length, quick_peel_travel);
  }
  const fs::path dir = fs::path(o.out_dir) / c.name;
  fs::create_directories(dir / "snapshots");
  out.output_dir = dir.string();
  if (o.progress)
    o.progress("peel " + c.name + ": " + std::to_string(cfg.seeds.size()) + " seeds on " +
               std::to_string(cfg.n_threads) + " threads");
  dpd::PeelRunOptions ro;
  ro.output_dir = dir.string();
  ro.snapshot_dir = (dir / "snapshots").string();
  ro.snapshot_seed = cfg.seeds.empty() ? 0 : cfg.seeds.front();
  out.result = dpd::run_peel(cfg, ro);
  const auto& runs = out.result.runs;
  out.result.mean.write_csv((dir / "peel.csv").string());
  // steady forces per seed and of the mean, energy-balance value, audit
  std::vector<double> f;
  double g = 0.0;
  for (const auto& r : runs) {
    f.push_back(steady_peel_force(r.table));
    g += r.interface_toughness / runs.size();
    out.max_audit_error = std::max(out.max_audit_error, std::abs(r.audit.residual()) /
                                                            std::max(1e-300, r.audit.drive_work));
  }
  out.steady_force = steady_peel_force(out.result.mean);
  double var = 0.0, fm = 0.0;
  for (double x : f)
    fm += x / f.size();
  for (double x : f)
    var += (x - fm) * (x - fm) / std::max<std::size_t>(1, f.size() - 1);
  out.steady_force_sd = std::sqrt(var);
  out.energy_balance_force = dpd::t_peel_energy_balance_force(g);

  JsonWriter j;
  j.begin_object();
  j.key("case").value(c.name);
  j.key("figures").begin_array();
  for (const auto& fg : c.figures)
    j.value(fg);
  j.end_array();
  j.key("label").value(c.label);
  j.key("description").value(c.description);
  j.key("quick").value(o.quick);
  j.key("matrix_model")
      .value(cfg.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean");
  j.key("width_mm").value(cfg.width);
  j.key("length_mm").value(cfg.length);
  j.key("alpha_deg").value(cfg.fibres.alpha_deg);
  j.key("k_mm_mean").value(cfg.k_mm_mean);
  j.key("k_mm_sd").value(cfg.k_mm_sd);
  j.key("l_crit_mean").value(cfg.l_crit_mean);
  j.key("l_crit_sd").value(cfg.l_crit_sd);
  j.key("n_seeds").value(static_cast<long>(runs.size()));
  j.key("n_threads").value(cfg.n_threads);
  j.key("ensemble_wall_seconds").value(out.result.wall_seconds);
  j.key("steady_force_mN_per_mm").value(out.steady_force);
  j.key("steady_force_sd_mN_per_mm").value(out.steady_force_sd);
  j.key("energy_balance_force_mN_per_mm").value(out.energy_balance_force);
  j.key("max_audit_error").value(out.max_audit_error);
  if (!runs.empty()) {
    j.key("n_particles").value(runs[0].n_particles);
    j.key("n_bonds").value(runs[0].n_bonds);
    j.key("time_step_s").value(runs[0].time_step);
  }
  j.key("runs").begin_array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    j.begin_object();
    j.key("seed").value(static_cast<long>(r.seed));
    j.key("wall_seconds").value(r.wall_seconds);
    j.key("cpu_seconds").value(r.cpu_seconds);
    j.key("steps").value(r.n_steps);
    j.key("broken").value(r.n_broken);
    j.key("bonds").value(r.n_bonds);
    j.key("fully_released").value(r.fully_released);
    j.key("max_broken_in_one_step").value(r.max_broken_in_one_step);
    j.key("steady_force_mN_per_mm").value(f[k]);
    j.key("interface_toughness_mJ_per_mm2").value(r.interface_toughness);
    j.key("audit_residual_over_work")
        .value(r.audit.residual() / std::max(1e-300, r.audit.drive_work));
    j.key("csv").value("peel_seed" + std::to_string(r.seed) + ".csv");
    j.end_object();
  }
  j.end_array();
  j.end_object();
  write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
  if (o.plots) {
    int rc = run_plot_script({"case", dir.string()}, (dir / "plots.log").string());
    // the figure plots of out_dir (peel_<figure>.png) with every case run there so far
    if (rc == 0)
      rc = run_plot_script({"figures", o.out_dir}, (dir / "plots_figures.log").string());
    if (rc != 0 && o.progress)
      o.progress("peel " + c.name + ": plots failed (see " + (dir / "plots.log").string() + ")");
  }
  if (o.progress) {
    std::ostringstream s;
    s << "peel " << c.name << ": steady force " << fmt(out.steady_force) << " +- "
      << fmt(out.steady_force_sd) << " mN/mm (G/2 = " << fmt(out.energy_balance_force)
      << "), audit error " << fmt(100 * out.max_audit_error, 2) << " %, " << std::fixed
      << std::setprecision(1) << out.result.wall_seconds << " s";
    o.progress(s.str());
  }
  return out;
}

std::string peel_report_section(const std::string& dir, const std::vector<PeelCase>& cases) {
  std::ostringstream md;
  // no heading: the report writes "## Peel tests" above this section
  if (cases.empty()) {
    md << "No peel case.\n";
    return md.str();
  }
  // figure plots (all variants of a figure in one PNG)
  run_plot_script({"figures", dir}, (fs::path(dir) / "plots_peel.log").string());
  md << "Ensemble-mean steady peel force per width (middle 60 % of the "
        "delamination range), its "
        "seed-to-seed standard deviation, and the energy-balance value G/2 of "
        "a T-peel with "
        "inextensible arms (G = broken-bond energy per area).\n\n";
  md << "| figure | variant | case | seeds | steady force (mN/mm) | SD | G/2 "
        "(mN/mm) | "
        "force / (G/2) | audit error | ensemble time (s) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<std::pair<const PeelCase*, std::map<std::string, double>>>> by;
  for (const auto& c : cases) {
    const fs::path s = fs::path(dir) / c.name / "summary.json";
    std::string figs;
    for (const auto& fg : c.figures)
      figs += (figs.empty() ? "" : ", ") + fg;
    if (!fs::exists(s)) {
      md << "| " << figs << " | " << c.label << " | " << c.name << " | not run | | | | | | |\n";
      continue;
    }
    auto n = read_numbers(s.string());
    for (const auto& fg : c.figures)
      by[fg].push_back({&c, n});
    md << "| " << figs << " | " << c.label << " | " << c.name << " | " << n["n_seeds"] << " | "
       << fmt(n["steady_force_mN_per_mm"]) << " | " << fmt(n["steady_force_sd_mN_per_mm"], 2)
       << " | " << fmt(n["energy_balance_force_mN_per_mm"]) << " | "
       << fmt(n["steady_force_mN_per_mm"] / n["energy_balance_force_mN_per_mm"], 3) << " | "
       << fmt(100 * n["max_audit_error"], 2) << " % | " << fmt(n["ensemble_wall_seconds"], 3)
       << " |\n";
  }
  md << "\nClaims of the paper, on the ensemble means:\n\n";
  auto claim = [&](const std::string& fig, const std::string& what,
                   const std::function<bool(const std::map<std::string, double>&,
                                            const std::map<std::string, double>&)>& is_first,
                   const std::string& name) {
    auto it = by.find(fig);
    if (it == by.end() || it->second.size() < 2) {
      md << "- " << what << ": not run\n";
      return;
    }
    const std::map<std::string, double>* hi = nullptr;
    const std::map<std::string, double>* lo = nullptr;
    for (const auto& [pc, n] : it->second) {
      (void)pc;
      for (const auto& [pc2, n2] : it->second)
        if (&n != &n2 && is_first(n, n2)) {
          hi = &n;
          lo = &n2;
        }
    }
    if (!hi) {
      md << "- " << what << ": variants not found in " << fig << "\n";
      return;
    }
    const double a = hi->at("steady_force_mN_per_mm"), b = lo->at("steady_force_mN_per_mm");
    md << "- " << what << ": " << fmt(a) << " vs " << fmt(b) << " mN/mm -> "
       << (a > b ? "**holds**" : "**does not hold**") << " (" << name << ")\n";
  };
  claim(
      "fig7", "30 deg peel force exceeds the 60 deg one",
      [](const auto& x, const auto& y) { return x.at("alpha_deg") < y.at("alpha_deg"); }, "fig7");
  claim(
      "fig8a", "doubling mean k_mm raises the peel force",
      [](const auto& x, const auto& y) { return x.at("k_mm_mean") > y.at("k_mm_mean"); }, "fig8a");
  claim(
      "fig8b", "l_crit SD 100% gives a slightly higher mean force than SD 25% (paper)",
      [](const auto& x, const auto& y) { return x.at("l_crit_sd") > y.at("l_crit_sd"); }, "fig8b");
  md << "\n";
  for (const auto& [fig, v] : by) {
    (void)v;
    const std::string png = "peel_" + fig + ".png";
    if (fs::exists(fs::path(dir) / png))
      md << "![" << fig << "](" << png << ")\n\n";
  }
  for (const auto& c : cases)
    if (fs::exists(fs::path(dir) / c.name / "peel_strip.png")) {
      md << "![snapshots " << c.name << "](" << c.name << "/peel_strip.png)\n\n";
      break;
    }
  return md.str();
}

std::string run_peel_cases_for_report(const std::string& case_dir, const std::string& out_dir,
                                      bool quick,
                                      const std::function<void(const std::string&)>& progress,
                                      int* n_failed) {
  const std::vector<PeelCase> cases = all_peel_cases(case_dir);
  for (const auto& c : cases) {
    PeelCaseOptions o;
    o.out_dir = out_dir;
    o.quick = quick;
    o.progress = progress;
    try {
      run_peel_case(c, o);
    } catch (const std::exception& e) {
      if (progress)
        progress("peel " + c.name + ": failed: " + e.what());
      if (n_failed)
        ++*n_failed;
    }
  }
  return peel_report_section(out_dir, cases);
}

} // namespace mesowall::compare
