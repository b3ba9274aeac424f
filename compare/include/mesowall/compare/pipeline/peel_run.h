#pragma once
/// @file peel_run.h
/// @brief The run of a peel case (the DPD ensemble: every seed, the ensemble mean, snapshots,
/// summary.json; the FE cohesive-zone reference; their plots) and of every peel case of a verify.

#include "mesowall/compare/case.h"
#include "mesowall/compare/peel_case.h"
#include "mesowall/continuum/fe/fe_peel.h"
#include "mesowall/continuum/peel_balance.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// The quick form of a peel case (PeelCaseOptions::quick): seeds, patch (mm), grip travel (mm).
inline constexpr std::size_t quick_peel_seeds = 2;
inline constexpr double quick_peel_width = 5.0;
inline constexpr double quick_peel_length = 5.0;
inline constexpr double quick_peel_travel = 2.0;

/// Options of a peel case run.
struct PeelCaseOptions {
  std::string out_dir = "results"; ///< writes out_dir/<case name>/
  /// Quick form (verify --quick): quick_peel_seeds seeds on a quick_peel_width x
  /// quick_peel_length patch at the case's resolution and drive, first quick_peel_travel mm of
  /// grip travel (~4 s CPU per seed instead of ~55 s for a full table-4 seed).
  bool quick = false;
  bool plots = true; ///< run compare/plots/plot_peel.py (and plot_peel_fe.py) on the case folder
  /// Models to run: Model::dpd (the particle ensemble) and/or Model::fe (the cohesive-zone
  /// reference); empty: the DPD only.
  std::vector<Model> models;
  std::function<void(const std::string&)> progress;
};

/// What a peel case run wrote and measured.
struct PeelCaseRun {
  std::string output_dir;
  bool ran_dpd = false, ran_fe = false;
  dpd::PeelResult result;
  double steady_force = 0.0;         ///< ensemble-mean peel force per width, steady part (mN/mm)
  double steady_force_sd = 0.0;      ///< standard deviation of the per-seed steady forces
  double energy_balance_force = 0.0; ///< G/2 of the ensemble-mean toughness (mN/mm)
  double max_audit_error = 0.0;      ///< largest |audit residual| / drive work over the seeds
  continuum::fe::FePeelRun fe;       ///< the FE reference (ran_fe)
  double fe_cpu_seconds = 0.0;       ///< CPU time of the thread that ran it
  /// Steady state of the extensible-arm energy balance 2 F λ = G + 2 w(λ) at the interface
  /// law's toughness (continuum/peel_balance.h), with the case's material as the arm.
  continuum::PeelBalance balance;
};

/// The FE cohesive-zone problem of a peel case: the case's layer thickness, precrack and
/// material (fibres at alpha from the peel direction; neo_hookean matrix only), its bond
/// population with the DPD scene's mean bond area as the homogenised law's A, bonded length =
/// length − precrack (of the quick patch with quick), the case's `fe` mesh, the run stopped when
/// the front reaches 85 % of the bonded length. Throws std::invalid_argument for
/// a case the FE peel does not model (wlc_pow matrix).
continuum::fe::FePeelProblem fe_peel_problem(const PeelCase& c, bool quick);

/// The extensible-arm energy balance of a peel case at toughness G (mJ/mm²): the arm is one
/// layer (H/2) of the case's GOH material in uniaxial tension along the peel direction.
continuum::PeelBalance peel_energy_balance(const PeelCase& c, double G);

/// Runs the models of a peel case and writes into out_dir/<name>/. DPD: every seed
/// (config.n_threads at a time), peel_seed<s>.csv per seed, peel.csv (the ensemble mean),
/// summary.json, snapshots/ (VTU series per seed and positions CSVs), and, with plots,
/// peel_force.png and peel_strip.png; columns of the CSVs: see dpd::PeelRun::table. FE:
/// fe.csv (columns of continuum::fe::FePeelRun::table: grip displacement, force per width, ...),
/// fe_summary.json (steady force, energy-balance force, size, time) and the VTU series fe/fe.pvd.
/// With plots, peel_fe_vs_dpd.png: the curves of whichever models are in the folder, the
/// energy-balance line and the case's experimental band.
PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& options = {});

/// Steady part of a peel curve: rows whose delamination length lies in the middle of the strip,
/// [a0 + 0.2 L, a0 + 0.8 L] with a0 the first and L the span of the table's delamination lengths.
double steady_peel_force(const mesowall::Table& table);

/// For `mesowall verify`: runs every peel case into out_dir (PeelCaseOptions::quick as given);
/// a failing case is reported on `progress`. Returns the number of cases that failed.
int run_peel_cases(const std::vector<PeelCase>& cases, const std::string& out_dir, bool quick,
                   const std::function<void(const std::string&)>& progress);

} // namespace mesowall::compare
