#pragma once
/// @file case_run.h
/// @brief Every model of one case, the comparison of every pair of them, and (through the
/// output layer, outputs.h) DIR/<case>/<model>.csv and summary.json.

#include "mesowall/compare/case.h"
#include "mesowall/compare/metrics.h"
#include "mesowall/compare/pipeline/model_run.h"

#include <chrono>
#include <string>
#include <vector>

namespace mesowall::compare {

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

/// The models of a case in run order (options.models if given, else the case's): the case's
/// reference first, so that pairs are "model against reference" where possible.
std::vector<Model> ordered_models(const Case& c, const RunOptions& options);

/// Every pair of runs with rows (a after b in the run order), compared on their common loads.
std::vector<PairComparison> compare_pairs(const std::vector<ModelResult>& runs);

/// The progress line of one model run ("case model status wall (cpu) size (reuse) (message)").
std::string progress_line(const Case& c, const ModelResult& r);

/// Completes a case whose models have all run: the pair comparisons, the case's model time,
/// its elapsed time since `started` and, if options.write and `write`, its outputs
/// (write_case_outputs(); else a staged VTK series is dropped).
void finish_case(CaseRun& run, const RunOptions& options, bool write,
                 std::chrono::steady_clock::time_point started);

/// Runs the models of one case one after the other, compares every pair of successful ones and
/// (if options.write) writes out_dir/<case>/ atomically. Throws std::runtime_error only for I/O
/// failures.
CaseRun run_case(const Case& c, const RunOptions& options = {});

} // namespace mesowall::compare
