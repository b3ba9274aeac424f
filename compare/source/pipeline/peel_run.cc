/// @file peel_run.cc
/// @brief The run of a peel case: every seed, the ensemble mean, summary.json, plots.

#include "mesowall/compare/pipeline/peel_run.h"

#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/report/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

/// The quick form: the paper's resolution, drive and interface on a 5 x 5 mm patch, 2 seeds,
/// the first 2 mm of grip travel; ~5 % of the particle-steps of one full seed per seed (the
/// force level is that of the full patch within ~3 %, the 30/60 deg order is not: docs/peel.md).
dpd::PeelConfig quick_form(dpd::PeelConfig cfg) {
  cfg.seeds.resize(std::min<std::size_t>(quick_peel_seeds, cfg.seeds.size()));
  cfg.width = std::min(cfg.width, quick_peel_width);
  cfg.length = std::min(cfg.length, quick_peel_length);
  cfg.end_displacement = std::min(cfg.length - cfg.precrack_length, quick_peel_travel);
  return cfg;
}

double audit_error(const dpd::PeelRun& r) {
  return r.audit.residual() / std::max(1e-300, r.audit.drive_work);
}

/// Steady forces per seed and of the mean, their spread, the energy-balance value, the audit.
std::vector<double> measure_ensemble(PeelCaseRun& out) {
  const auto& runs = out.result.runs;
  std::vector<double> f;
  double g = 0.0;
  for (const auto& r : runs) {
    f.push_back(steady_peel_force(r.table));
    g += r.interface_toughness / runs.size();
    out.max_audit_error = std::max(out.max_audit_error, std::abs(audit_error(r)));
  }
  out.steady_force = steady_peel_force(out.result.mean);
  double var = 0.0, fm = 0.0;
  for (double x : f)
    fm += x / f.size();
  for (double x : f)
    var += (x - fm) * (x - fm) / std::max<std::size_t>(1, f.size() - 1);
  out.steady_force_sd = std::sqrt(var);
  out.energy_balance_force = dpd::t_peel_energy_balance_force(g);
  return f;
}

Json peel_summary(const PeelCase& c, const dpd::PeelConfig& cfg, bool quick,
                  const PeelCaseRun& out, const std::vector<double>& seed_forces) {
  const auto& runs = out.result.runs;
  Json j;
  j["case"] = c.name;
  j["figures"] = c.figures;
  j["label"] = c.label;
  j["description"] = c.description;
  j["quick"] = quick;
  j["matrix_model"] =
      cfg.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean";
  j["width_mm"] = cfg.width;
  j["length_mm"] = cfg.length;
  j["alpha_deg"] = cfg.fibres.alpha_deg;
  j["k_mm_mean"] = cfg.k_mm_mean;
  j["k_mm_sd"] = cfg.k_mm_sd;
  j["l_crit_mean"] = cfg.l_crit_mean;
  j["l_crit_sd"] = cfg.l_crit_sd;
  j["n_seeds"] = static_cast<long>(runs.size());
  j["n_threads"] = cfg.n_threads;
  j["ensemble_wall_seconds"] = out.result.wall_seconds;
  j["steady_force_mN_per_mm"] = out.steady_force;
  j["steady_force_sd_mN_per_mm"] = out.steady_force_sd;
  j["energy_balance_force_mN_per_mm"] = out.energy_balance_force;
  j["max_audit_error"] = out.max_audit_error;
  if (!runs.empty()) {
    j["n_particles"] = runs[0].n_particles;
    j["n_bonds"] = runs[0].n_bonds;
    j["time_step_s"] = runs[0].time_step;
  }
  Json& seeds = j["runs"] = Json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    seeds.push_back({{"seed", static_cast<long>(r.seed)},
                     {"wall_seconds", r.wall_seconds},
                     {"cpu_seconds", r.cpu_seconds},
                     {"steps", r.n_steps},
                     {"broken", r.n_broken},
                     {"bonds", r.n_bonds},
                     {"fully_released", r.fully_released},
                     {"max_broken_in_one_step", r.max_broken_in_one_step},
                     {"steady_force_mN_per_mm", seed_forces[k]},
                     {"interface_toughness_mJ_per_mm2", r.interface_toughness},
                     {"audit_residual_over_work", audit_error(r)},
                     {"csv", "peel_seed" + std::to_string(r.seed) + ".csv"}});
  }
  return j;
}

/// The case's plots, then the figure plots of out_dir with every case run there so far.
void plot_case(const fs::path& dir, const PeelCaseOptions& o, const std::string& name) {
  int rc = run_plot_script("plot_peel.py", {"case", dir.string()}, (dir / "plots.log").string());
  if (rc == 0)
    rc = run_plot_script("plot_peel.py", {"figures", o.out_dir},
                         (dir / "plots_figures.log").string());
  if (rc != 0 && o.progress)
    o.progress("peel " + name + ": plots failed (see " + (dir / "plots.log").string() + ")");
}

} // namespace

double steady_peel_force(const mesowall::Table& table) {
  const auto a = table.column("delamination_length_mm");
  if (a.empty())
    throw std::runtime_error("steady_peel_force: empty table");
  const double lo = *std::min_element(a.begin(), a.end());
  const double hi = *std::max_element(a.begin(), a.end());
  return dpd::mean_peel_force(table, lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo));
}

PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& o) {
  PeelCaseRun out;
  const dpd::PeelConfig cfg = o.quick ? quick_form(c.config) : c.config;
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
  out.result.mean.write_csv((dir / "peel.csv").string());
  const std::vector<double> seed_forces = measure_ensemble(out);
  write_json_atomically((dir / "summary.json").string(),
                        peel_summary(c, cfg, o.quick, out, seed_forces));
  if (o.plots)
    plot_case(dir, o, c.name);
  if (o.progress) {
    std::ostringstream s;
    s << std::setprecision(4) << "peel " << c.name << ": steady force " << out.steady_force
      << " +- " << out.steady_force_sd << " mN/mm (G/2 = " << out.energy_balance_force
      << "), audit error " << std::setprecision(2) << 100 * out.max_audit_error << " %, "
      << std::fixed << std::setprecision(1) << out.result.wall_seconds << " s";
    o.progress(s.str());
  }
  return out;
}

int run_peel_cases(const std::vector<PeelCase>& cases, const std::string& out_dir, bool quick,
                   const std::function<void(const std::string&)>& progress) {
  int n_failed = 0;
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
      ++n_failed;
    }
  }
  return n_failed;
}

} // namespace mesowall::compare
