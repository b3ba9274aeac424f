#pragma once
/// @file scheduler.h
/// @brief Runs the models of many cases on a few threads, each model with equal inputs once.

#include "mesowall/compare/pipeline/cache_key.h"
#include "mesowall/compare/pipeline/case_run.h"

#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Runs several cases with options.n_threads threads: every (case, model) is a task; the cheap
/// algebraic references (membrane, thick wall, Cauchy-Born) start first, then the DPD runs
/// longest-expected first; the FE tasks run on the calling thread (deal.II/MPI) before it helps
/// with the rest, the others on any thread. A model whose inputs equal those of an earlier case
/// (model_input_key(); e.g. the neo_hookean and wlc_pow variants of a tube share every continuum
/// reference; a study variant equal to the case itself) is run once and its result reused
/// (ModelResult::reused_from). Each case is compared and written (finish_case()) as soon as its
/// last model finishes; `on_case` (if set) is then called with it, serialised with the progress
/// lines. Returns the runs in the order of `cases`. With options.across_ranks under mpirun with
/// more than one rank: run_cases_across_ranks() (ranks.h).
std::vector<CaseRun> run_cases(const std::vector<Case>& cases, const RunOptions& options,
                               const std::function<void(const CaseRun&)>& on_case = nullptr);

/// Expected cost of a model run within its kind (the order of the tasks, the split across
/// ranks): DPD by estimated particles x load steps, FE by refinement and degree.
double expected_cost(const Case& c, Model m);

} // namespace mesowall::compare
