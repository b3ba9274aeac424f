/// @file peel_run.cc
/// @brief The run of a peel case: the DPD ensemble (every seed, the ensemble mean, summary.json),
/// the FE cohesive-zone reference (fe.csv, fe_summary.json, fe/), the plots.

#include "mesowall/compare/pipeline/peel_run.h"

#include "mesowall/compare/pipeline/model_run.h"
#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/report/report.h"
#include "mesowall/continuum/membrane.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

Json peel_summary(const PeelCase& c, const dpd::PeelConfig& cfg, bool quick, const PeelCaseRun& out,
                  const std::vector<double>& seed_forces) {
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

namespace {

constexpr double pi = 3.14159265358979323846;

bool selected(const PeelCaseOptions& o, Model m) {
  if (o.models.empty())
    return m == Model::dpd;
  return std::find(o.models.begin(), o.models.end(), m) != o.models.end();
}

/// The DPD ensemble into dir: seeds, peel.csv, summary.json, its own plots.
void run_dpd_ensemble(const PeelCase& c, const PeelCaseOptions& o, const fs::path& dir,
                      PeelCaseRun& out) {
  const dpd::PeelConfig cfg = o.quick ? quick_form(c.config) : c.config;
  fs::create_directories(dir / "snapshots");
  if (o.progress)
    o.progress("peel " + c.name + ": " + std::to_string(cfg.seeds.size()) + " seeds on " +
               std::to_string(cfg.n_threads) + " threads");
  dpd::PeelRunOptions ro;
  ro.output_dir = dir.string();
  ro.snapshot_dir = (dir / "snapshots").string();
  ro.snapshot_seed = cfg.seeds.empty() ? 0 : cfg.seeds.front();
  out.result = dpd::run_peel(cfg, ro);
  out.ran_dpd = true;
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
}

Json fe_summary(const PeelCase& c, bool quick, const continuum::fe::FePeelProblem& pb,
                const PeelCaseRun& out) {
  const continuum::fe::FePeelRun& r = out.fe;
  Json j;
  j["case"] = c.name;
  j["quick"] = quick;
  j["bond_area_mm2"] = pb.bonds.bond_area;
  j["bonded_length_mm"] = pb.bonded_length;
  j["cell_length_mm"] = pb.cell_length;
  j["cells_through_layer"] = pb.cells_through_layer;
  j["refinement"] = pb.refinement;
  j["grip_step_mm"] = pb.step;
  j["viscosity_kPa"] = pb.viscosity;
  j["n_dofs"] = r.n_dofs;
  j["n_cells"] = r.n_cells;
  j["steps"] = r.n_steps;
  j["step_cuts"] = r.n_step_cuts;
  j["newton_iterations"] = r.newton_iterations;
  j["wall_seconds"] = r.wall_seconds;
  j["cpu_seconds"] = out.fe_cpu_seconds;
  j["steady_force_mN_per_mm"] = r.steady_force;
  j["steady_force_row_sd_mN_per_mm"] = r.steady_force_sd;
  j["peak_force_mN_per_mm"] = r.peak_force;
  j["steady_arm_stretch"] = r.steady_arm_stretch;
  j["toughness_mJ_per_mm2"] = r.toughness;
  j["apparent_toughness_mJ_per_mm2"] = r.apparent_toughness;
  j["energy_balance_force_mN_per_mm"] = out.balance.force_per_width;
  j["energy_balance_arm_stretch"] = out.balance.lambda;
  j["csv"] = "fe.csv";
  j["vtk"] = "fe/fe.pvd";
  return j;
}

/// The FE reference into dir: fe.csv, fe_summary.json, fe/ (VTU series).
void run_fe_reference(const PeelCase& c, const PeelCaseOptions& o, const fs::path& dir,
                      PeelCaseRun& out) {
  continuum::fe::FePeelProblem pb = fe_peel_problem(c, o.quick);
  fs::create_directories(dir / "fe");
  pb.options.output_dir = (dir / "fe").string();
  pb.options.output_name = "fe";
  if (o.progress)
    o.progress("peel " + c.name + ": FE cohesive-zone reference");
  const double cpu0 = thread_cpu_seconds();
  out.fe = continuum::fe::solve_peel(pb, MPI_COMM_SELF);
  out.fe_cpu_seconds = thread_cpu_seconds() - cpu0;
  out.ran_fe = true;
  out.balance = peel_energy_balance(c, out.fe.toughness);
  out.fe.table.write_csv((dir / "fe.csv").string());
  write_json_atomically((dir / "fe_summary.json").string(), fe_summary(c, o.quick, pb, out));
  if (o.progress) {
    std::ostringstream s;
    s << std::setprecision(5) << "peel " << c.name << ": FE steady force " << out.fe.steady_force
      << " mN/mm, energy balance " << out.balance.force_per_width
      << " (G/2 = " << out.fe.toughness / 2 << "); " << out.fe.n_dofs << " dofs, " << out.fe.n_steps
      << " steps, " << std::fixed << std::setprecision(1) << out.fe_cpu_seconds << " s CPU";
    o.progress(s.str());
  }
}

/// peel_fe_vs_dpd.png: the DPD and FE curves in dir, the energy balance, the experiment.
void plot_models(const fs::path& dir, const PeelCase& c, const PeelCaseOptions& o, double balance) {
  std::vector<std::string> args = {dir.string()};
  if (balance > 0.0) {
    args.push_back("--balance");
    args.push_back(std::to_string(balance));
  }
  if (c.experiment.force > 0.0) {
    args.insert(args.end(), {"--experiment", std::to_string(c.experiment.force),
                             std::to_string(c.experiment.force_sd)});
    if (!c.experiment.source.empty())
      args.insert(args.end(), {"--source", c.experiment.source});
  }
  const std::string log = (dir / "plots_fe.log").string();
  const int rc = run_plot_script("plot_peel_fe.py", args, log);
  if (!o.progress)
    return;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("plot_peel_fe: skipped", 0) == 0)
      o.progress("note: " + line);
  if (rc != 0)
    o.progress("peel " + c.name + ": plot_peel_fe.py failed (see " + log + ")");
}

} // namespace

continuum::fe::FePeelProblem fe_peel_problem(const PeelCase& c, bool quick) {
  const dpd::PeelConfig& d = c.config;
  if (d.matrix.model != dpd::MatrixConfig::Model::neo_hookean)
    throw std::invalid_argument(c.file + ": the FE peel models a neo_hookean matrix only");
  continuum::fe::FePeelProblem pb;
  if (d.fibres.layout == dpd::FibreConfig::Layout::two_fibre)
    pb.material = continuum::GohParameters::two_fibre_sheet(
        d.matrix.mu0, d.fibres.diagonal.k1, d.fibres.diagonal.k2, d.fibres.alpha_deg * pi / 180.0);
  else
    pb.material.mu = d.matrix.mu0;
  // The homogenised law's bond area: the mean of the DPD scene's (built once, no dynamics).
  const dpd::PeelConfig geo = quick ? quick_form(d) : d;
  const dpd::PeelScene scene = dpd::build_peel_scene(geo, geo.seeds.empty() ? 1 : geo.seeds[0]);
  if (scene.bond_area.empty())
    throw std::invalid_argument(c.file + ": the peel scene has no inter-layer bonds");
  double area = 0.0;
  for (double a : scene.bond_area)
    area += a / static_cast<double>(scene.bond_area.size());
  pb.bonds.k_mean = d.k_mm_mean;
  pb.bonds.k_sd = d.k_mm_sd;
  pb.bonds.l_crit_mean = d.l_crit_mean;
  pb.bonds.l_crit_sd = d.l_crit_sd;
  pb.bonds.bond_area = area;
  pb.thickness = d.thickness;
  pb.precrack_length = scene.precrack_length > 0.0 ? scene.precrack_length : d.precrack_length;
  pb.bonded_length = geo.length - pb.precrack_length;
  pb.width = 0.1;
  pb.cell_length = c.fe.cell_length;
  pb.cells_through_layer = c.fe.cells_through_layer;
  pb.refinement = c.fe.refinement;
  pb.step = c.fe.grip_step;
  pb.viscosity = c.fe.viscosity;
  pb.grip_travel = 4.0 * geo.length; // the run stops at the front's stop fraction first
  pb.stop_fraction = 0.85;
  return pb;
}

continuum::PeelBalance peel_energy_balance(const PeelCase& c, double G) {
  const continuum::fe::FePeelProblem pb = fe_peel_problem(c, false);
  const continuum::GohMembraneLaw arm(continuum::GohMaterial(pb.material), pb.thickness / 2,
                                      continuum::GohMembraneLaw::Frame::sheet);
  return continuum::t_peel_steady_state(arm, G);
}

PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& o) {
  PeelCaseRun out;
  const fs::path dir = fs::path(o.out_dir) / c.name;
  fs::create_directories(dir);
  out.output_dir = dir.string();
  for (Model m : o.models)
    if (m != Model::dpd && m != Model::fe)
      throw std::invalid_argument("peel cases run the models dpd and fe (got " + to_string(m) +
                                  ")");
  if (selected(o, Model::dpd))
    run_dpd_ensemble(c, o, dir, out);
  if (selected(o, Model::fe))
    run_fe_reference(c, o, dir, out);
  if (o.plots && (out.ran_fe || c.experiment.force > 0.0)) {
    if (!out.ran_fe) // the balance at the interface law's toughness, without the FE run
      out.balance = peel_energy_balance(
          c, continuum::CohesiveLaw(fe_peel_problem(c, o.quick).bonds).toughness());
    plot_models(dir, c, o, out.balance.force_per_width);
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
