#pragma once
/// @file peel_run.h
/// @brief The run of a peel case (every seed, the ensemble mean, snapshots, summary.json,
/// plots) and of every peel case of a verify.

#include "mesowall/compare/peel_case.h"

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
  bool plots = true;               ///< run compare/plots/plot_peel.py on the case folder
  std::function<void(const std::string&)> progress;
};

/// What a peel case run wrote and measured.
struct PeelCaseRun {
  std::string output_dir;
  dpd::PeelResult result;
  double steady_force = 0.0;         ///< ensemble-mean peel force per width, steady part (mN/mm)
  double steady_force_sd = 0.0;      ///< standard deviation of the per-seed steady forces
  double energy_balance_force = 0.0; ///< G/2 of the ensemble-mean toughness (mN/mm)
  double max_audit_error = 0.0;      ///< largest |audit residual| / drive work over the seeds
};

/// Runs every seed of a peel case (config.n_threads at a time) and writes into
/// out_dir/<name>/: peel_seed<s>.csv per seed, peel.csv (the ensemble mean), summary.json,
/// snapshots/ (VTU series per seed and positions CSVs), and, with plots, peel_force.png and
/// peel_strip.png. Columns of the CSVs: see dpd::PeelRun::table.
PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& options = {});

/// Steady part of a peel curve: rows whose delamination length lies in the middle of the strip,
/// [a0 + 0.2 L, a0 + 0.8 L] with a0 the first and L the span of the table's delamination lengths.
double steady_peel_force(const mesowall::Table& table);

/// For `mesowall verify`: runs every peel case into out_dir (PeelCaseOptions::quick as given);
/// a failing case is reported on `progress`. Returns the number of cases that failed.
int run_peel_cases(const std::vector<PeelCase>& cases, const std::string& out_dir, bool quick,
                   const std::function<void(const std::string&)>& progress);

} // namespace mesowall::compare
