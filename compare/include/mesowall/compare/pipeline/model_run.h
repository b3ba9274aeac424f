#pragma once
/// @file model_run.h
/// @brief One model's run on a case: the model adapters (DPD, GOH membrane, thick wall, FE,
/// Cauchy-Born membrane) behind one call, run_model(), each returning its table in the output
/// contract (output_contract.h) with its wall and CPU time and its size.

#include "mesowall/common/table.h"
#include "mesowall/compare/case.h"

#include <functional>
#include <map>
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
  /// DPD: largest fibre-matrix binding slip over the run (mm; 0 without fibres), and its ratio to
  /// the lattice edge l0 / 2^refinement.
  double binding_slip = 0.0, binding_slip_ratio = 0.0;
  /// DPD: the binding stiffness k_mf at the end of the run (mN/mm), and the load steps solved
  /// again with a stiffer binding (dpd::DpdRun::binding_stiffness, n_binding_raises).
  double binding_stiffness = 0.0;
  int binding_raises = 0;
  /// A result that is suspect although the run converged (empty: none), e.g. the binding slip.
  std::string warning;
  /// run_cases(): the result is that of this (earlier) case, whose inputs were equal; the
  /// wall time is that run's (summary.json reports 0 for this case).
  std::string reused_from;
  bool ok() const { return status == "ok"; }
};

/// The DPD result is flagged (ModelResult::warning) when its binding slip exceeds this fraction of
/// the lattice edge: the fibre particles then do not follow the matrix as the homogenised wall's
/// fibres do. On the sweep's cases the stretch errors were about a tenth of the slip ratio (slip
/// 0.7 % of the edge: 0.05 %; 17 %: 1.8 %; 240 %: 26 %); the shipped cases slide by <= 0.14 %
/// (docs/dpd-engine.md "Binding slip").
constexpr double binding_slip_warning_ratio = 0.05;

/// Options of run_model(), run_case() and run_cases().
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
  /// run_cases() under mpirun with more than one rank: the cases split across the ranks
  /// (ranks.h), each rank running and writing its own, every case's run returned on every
  /// rank. false: every rank runs every case (the FE of each across all ranks).
  bool across_ranks = false;
  /// This process runs its models alone: the FE on MPI_COMM_SELF, and it writes its case
  /// folders itself (set for each rank by the split across ranks). false: the FE on
  /// MPI_COMM_WORLD, only rank 0 writes.
  bool rank_alone = false;
  /// run_cases(): models whose inputs equal those of a case run on another rank (model input
  /// key -> that case's name). Such a model runs here too (it is a cheap reference), and is
  /// reported as reused from that case, as in a run on one rank.
  std::map<std::string, std::string> first_case_with_key;
};

/// Runs one model of a case (never throws for a model failure: status "failed"). With
/// options.write, a model that writes a VTK series stages it (outputs.h, vtk_staging()) for
/// write_case_outputs().
ModelResult run_model(const Case& c, Model m, const RunOptions& options = {});

/// CPU time of the calling thread (s).
double thread_cpu_seconds();

} // namespace mesowall::compare
