#pragma once
/// @file runner.h
/// @brief Runs the models of one case (DPD, GOH membrane, thick wall, FE, Cauchy-Born membrane),
/// brings their tables to the output contract (SPEC §6: first column the load with its unit,
/// closed-vessel axial force where the case asks for it), compares every pair of models and
/// writes DIR/<case>/<model>.csv and summary.json atomically.

#include "mesowall/common/table.h"
#include "mesowall/compare/case.h"
#include "mesowall/compare/metrics.h"
#include "mesowall/compare/pipeline/cache_key.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// One model's run on a case.
struct ModelResult {
  Model model = Model::membrane;
  /// "ok"; "failed" (message says why); "unavailable" (not built into this program yet);
  /// "not_applicable" (e.g. a thick wall for a sheet).
  std::string status = "ok";
  std::string message;
  Table table; ///< in the output contract (load column first)
  double wall_seconds = 0.0;
  /// CPU time of the thread that ran the model (all models are single-threaded here): the cost
  /// on an idle core, independent of how loaded the machine was.
  double cpu_seconds = 0.0;
  long n_particles = 0;        ///< DPD (or the Cauchy-Born patch): particles
  long n_dofs = 0;             ///< FE: displacement DoFs
  long n_cells = 0;            ///< FE: active cells
  int n_quadrature_points = 0; ///< thick wall
  int n_steps = 0;             ///< reported load steps
  std::vector<int> iterations; ///< per reported step: solver / Newton iterations (if known)
  /// run_cases(): the result is that of this (earlier) case, whose inputs were equal; the
  /// wall time is that run's (summary.json reports 0 for this case).
  std::string reused_from;
  bool ok() const { return status == "ok"; }
};

/// The comparison of two models (a against reference b).
struct PairComparison {
  Model a, b;
  TableDifference difference;
};

/// Everything one `mesowall run` produces.
struct CaseRun {
  Case c;
  std::vector<ModelResult> runs;
  std::vector<PairComparison> pairs; ///< every pair of successful runs (a after b in the list)
  double wall_seconds = 0.0;         ///< sum of the model runs' wall times (the case's cost)
  double elapsed_seconds = 0.0; ///< first model start to outputs written (concurrent runs overlap)
  std::string output_dir;       ///< DIR/<case> (empty if nothing was written)
  /// The run of one model; nullptr if it was not run.
  const ModelResult* find(Model m) const;
};

/// Options of run_case().
struct RunOptions {
  std::string out_dir = "results"; ///< outputs go to out_dir/<case name>/
  std::vector<Model> models;       ///< empty: the case's models
  bool write = true;               ///< write CSVs and summary.json
  bool quick = false;              ///< verify --quick: cheapest settings of each model
  /// Progress lines ("case model status time"); null: silent. run_cases() calls it from its
  /// worker threads, one call at a time.
  std::function<void(const std::string&)> progress;
  /// run_cases(): threads running models at once (the calling thread is one of them; the FE runs
  /// only there, because deal.II/MPI are not used from other threads). <= 0: 2.
  int n_threads = 2;
  /// run_cases(): only the first n_written cases are written (the rest, e.g. the variants of a
  /// convergence study, are returned only). Negative: all.
  long n_written = -1;
};

/// Runs one model of a case (never throws for a model failure: status "failed").
ModelResult run_model(const Case& c, Model m, const RunOptions& options = {});

/// Brings a model's raw table to the case's output contract: first column renamed/scaled to
/// c.load_column() (P_kPa -> P_mmHg for mmHg cases), and, for closed-vessel cases, the column
/// axial_force_mN replaced by the closed-vessel force f = f_open − π r_in² P (SPEC §5) computed
/// from axial_force_closed_mN if present, else from axial_force_mN and r_in_mm.
Table to_output_contract(const Case& c, Model m, Table raw);

/// Runs the models, compares every pair of successful ones and (if options.write) writes
/// out_dir/<case>/<model>.csv and summary.json atomically (the case folder is assembled under
/// a temporary name and renamed into place). Throws std::runtime_error only for I/O failures.
CaseRun run_case(const Case& c, const RunOptions& options = {});

/// Runs several cases with options.n_threads threads: every (case, model) is a task; the cheap
/// algebraic references (membrane, thick wall, Cauchy-Born) start first, then the DPD runs
/// longest-expected first; the FE tasks run on the calling thread (deal.II/MPI) before it helps
/// with the rest, the others on any thread. A continuum model (membrane, thick
/// wall, FE, Cauchy-Born) whose inputs equal those of an earlier case (e.g. the neo_hookean and
/// wlc_pow variants of a tube share every continuum reference; a study variant equal to the
/// case itself) is run once and its result reused (ModelResult::reused_from). Each case is compared
/// and written (as run_case() does) as soon as its last model finishes; `on_case` (if set) is then
/// called with it, serialised with the progress lines. Returns the runs in the order of `cases`.
std::vector<CaseRun> run_cases(const std::vector<Case>& cases, const RunOptions& options,
                               const std::function<void(const CaseRun&)>& on_case = nullptr);

/// The summary.json text of a run (SPEC §6: per model wall time, particle or DoF count, steps or
/// Newton iterations; per pair max absolute and relative difference of each quantity).
std::string summary_json(const CaseRun& run);

/// Writes run's CSVs and summary.json into out_dir/<case>/ atomically; returns that folder.
std::string write_case_outputs(const CaseRun& run, const std::string& out_dir);

} // namespace mesowall::compare
