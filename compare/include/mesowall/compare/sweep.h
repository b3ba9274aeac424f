#pragma once
/// @file sweep.h
/// @brief The verification sweep: N cases drawn (seeded, reproducible) from a documented parameter
/// space (docs/verification-sweep.md), each run with the defaults on the DPD at the paper's
/// resolution (20 particles around a tube, 20 across a sheet) and at 4x the particles, and on the
/// references (GOH membrane for neo_hookean, Cauchy-Born membrane for wlc_pow, thick wall and FE
/// for tubes); the per-case table, the error distributions against the goals, and a report section.

#include "mesowall/compare/case.h"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Largest fibre exponent k2 E^2 a drawn load reaches ("the material's limit"): the fibre stress
/// is then e^5 ~ 150 times its small-strain value (the table-1 tube at 20 kPa is at 0.5); beyond,
/// the stretch barely grows while the load grows exponentially.
constexpr double sweep_exponent_limit = 5.0;

/// What the sweep draws and how it runs.
struct SweepOptions {
  int n_cases = 200;      ///< cases drawn; case k is the same for every n_cases > k (one stream)
  std::uint64_t seed = 1; ///< equal seeds give equal cases
  bool refine = true;     ///< also run the DPD at refinement 1 (4x the particles)
  bool fe = true;         ///< run the FE on the tubes
  int n_threads = 2;      ///< threads of run_cases()
  std::string out_dir = "results"; ///< outputs go to out_dir/sweep/
  /// Progress lines; null: silent.
  std::function<void(const std::string&)> progress;
};

/// One drawn case: its parameters (also written as a .prm file) and the Case parsed from it.
struct SweepSample {
  int index = 0;
  std::string name;     ///< sweep_NNNN
  std::string axial;    ///< tube: "open", "fixed_stretch", "axial_force"; sheet: "edge_force"
  double target = 0.0;  ///< the stretch the load is sized for (largest in-plane stretch)
  std::string prm_text; ///< the case file
  Case c;               ///< parsed from prm_text by the case parser
};

/// Draws the cases (no computation besides the membrane solves that size each load).
std::vector<SweepSample> draw_sweep_cases(const SweepOptions& options);

/// Measured outcome of one case.
struct SweepCaseResult {
  SweepSample sample;
  /// "converged", "physical_limit" (stopped in a named domain limit of a term), "failed".
  std::string status;
  std::string cause;       ///< failure message (empty if converged)
  std::string status_fine; ///< the same for the refinement-1 run ("" if not run)
  std::string cause_fine;
  std::string reference; ///< "membrane" or "cauchy_born"
  /// Max over the common load points of |DPD − ref| / |ref| for the two in-plane stretches
  /// (tube: lambda_theta, lambda_z; sheet: lambda_x, lambda_y), paper resolution and 4x; NaN
  /// where not available.
  double err[2] = {0.0, 0.0};
  double err_fine[2] = {0.0, 0.0};
  bool error_falls = true; ///< both errors smaller at 4x (or both below 1e-4)
  /// FE against the thick wall (tubes): max relative difference in outer diameter and lambda_z.
  std::string fe_status;
  double fe_err_od = 0.0, fe_err_lz = 0.0;
  double cpu_dpd = 0.0, cpu_dpd_fine = 0.0, cpu_fe = 0.0; ///< CPU seconds
  long n_particles = 0, n_particles_fine = 0;
  int newton_iterations = 0, newton_iterations_fine = 0;
  /// Per reported load of the paper-resolution run: load / max load and the two errors (for
  /// the plot of error against load), and the same at 4x.
  std::vector<double> load_fraction;
  std::vector<double> err_at_load[2];
  std::vector<double> err_fine_at_load[2];
};

/// Statistics of one error column over the converged cases.
struct SweepStatistic {
  int n = 0;
  double median = 0.0, p95 = 0.0, max = 0.0;
};

/// The whole sweep.
struct SweepResult {
  SweepOptions options;
  std::vector<SweepCaseResult> cases;
  double wall_seconds = 0.0;
  int n_converged = 0, n_physical_limit = 0, n_failed = 0, n_not_falling = 0;
  SweepStatistic err[2], err_fine[2], fe_od, fe_lz;
  int n_fe_over = 0; ///< tubes with FE > 0.5 % against the thick wall
};

/// Goals of the sweep (docs/verification-sweep.md).
struct SweepGoals {
  double err_theta = 0.01, err_z = 0.03; ///< paper resolution, 95th percentile
  double err_fine = 0.01;                ///< 4x, both stretches, 95th percentile
  double fe = 0.005;                     ///< FE vs thick wall, every tube
};

/// Draws and runs the sweep; writes out_dir/sweep/sweep.csv, sweep_loads.csv, sweep.md and the
/// case files (cases/NAME.prm) there, and every run's outputs under out_dir/sweep/runs/.
SweepResult run_sweep(const SweepOptions& options);

/// Fills the statistics of r from r.cases.
void summarise_sweep(SweepResult& r);

/// The report section (markdown) of a sweep.
std::string sweep_report(const SweepResult& r, const SweepGoals& goals = {});

/// Percentile (linear interpolation between order statistics, p in [0, 1]) of finite values.
double percentile(std::vector<double> v, double p);

} // namespace mesowall::compare

namespace mesowall::compare {

/// `mesowall sweep [--cases N] [--seed S] [--out DIR] [--threads N] [--no-refinement] [--no-fe]`:
/// runs the sweep, prints the report section; exit code 0 if every case converged (or stopped at
/// a named physical limit), 1 otherwise, 2 for bad arguments.
int sweep_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The usage lines of the sweep command.
std::string sweep_usage();

} // namespace mesowall::compare
