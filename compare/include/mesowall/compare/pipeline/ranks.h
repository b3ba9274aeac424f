#pragma once
/// @file ranks.h
/// @brief A batch of cases split across MPI ranks: work items, their static assignment, the
/// gathering of every rank's runs (`mpirun -np N mesowall verify | sweep`).
///
/// A work item is a set of cases that share a DPD or FE run (equal model_input_key(): the
/// neo_hookean and wlc_pow twins of a case share the FE; a study level equal to its case shares
/// the case's DPD), so that the reuse of a one-rank run is kept. The items go to the ranks by
/// their expected cost, longest first to the least loaded rank: a function of the cases and the
/// rank count only, never of the timing. Each rank runs its items with run_cases() (the FE on
/// MPI_COMM_SELF), writes its case folders itself, and the runs of all ranks are gathered onto
/// every rank in the order of the cases: the outputs are those of one rank, bit for bit, but
/// for the times.

#include "mesowall/compare/pipeline/case_run.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Rank of this process in MPI_COMM_WORLD (0 without MPI).
int world_rank();

/// Ranks in MPI_COMM_WORLD (1 without MPI).
int world_size();

/// The work items of a batch: groups of case indices (each in increasing order, the groups by
/// their first case) joined by an equal DPD or FE input key.
std::vector<std::vector<std::size_t>> work_items(const std::vector<Case>& cases,
                                                 const RunOptions& options);

/// Expected seconds of one item's model runs (a run that an earlier case of the batch made is
/// not counted again).
double item_cost(const std::vector<Case>& cases, const std::vector<std::size_t>& item,
                 const RunOptions& options);

/// The rank of each item: longest first to the rank with the least cost so far (ties: the lower
/// rank, then the earlier item). Deterministic.
std::vector<int> assign_to_ranks(const std::vector<double>& costs, int n_ranks);

/// run_cases() across the ranks of MPI_COMM_WORLD (see above). Every rank returns every case's
/// run. A rank whose batch throws (an output that cannot be written) does not stop the others:
/// once all have finished, every rank throws one std::runtime_error naming each failed rank and
/// its message.
std::vector<CaseRun> run_cases_across_ranks(const std::vector<Case>& cases,
                                            const RunOptions& options,
                                            const std::function<void(const CaseRun&)>& on_case);

/// Sum of `n` over the ranks (n itself without MPI); a barrier.
long sum_over_ranks(long n);

/// The encoding of a case's run that run_cases_across_ranks() sends between ranks (everything but
/// the case, which every rank has, and the pair comparisons, recomputed from the runs).
std::string encode_run(const CaseRun& run);

/// The run of `c` from encode_run()'s bytes (its pairs recomputed); throws std::runtime_error if
/// the bytes end early.
CaseRun decode_run(const Case& c, const std::string& bytes);

} // namespace mesowall::compare
