#pragma once
/// @file threads.h
/// @brief The thread count of the DPD engine's parallel passes (forces, energies, Hessian
/// triplets; scene.h "Threads") and the one parallel loop they use (TBB underneath).

#include <cstddef>
#include <functional>

namespace mesowall::dpd {

/// Limits the engine's parallel passes to n threads (n >= 1); n <= 0: the default, which is the
/// environment variable MESOWALL_THREADS when set to a positive integer, else every core. The
/// results do not depend on it (bitwise): the work is split by a fixed particle partition
/// (BlockPartition), never by the thread count. Process wide (a tbb::global_control); an
/// enclosing tbb::task_arena limits it further.
void set_threads(int n);

/// The current limit set by set_threads() (or its default), >= 1.
int threads();

/// Runs body with the engine's parallel passes on at most n threads (a tbb::task_arena of n
/// threads; SolverConfig::n_threads, the case entry `dpd/threads`); n <= 0: body() as it is,
/// under the process-wide limit of set_threads(). The results do not depend on n.
void run_with_threads(int n, const std::function<void()>& body);

/// Runs body(i) for i in [0, n), in parallel on up to threads() threads; each index is one task,
/// so body must only write data that no other index writes. n <= 1 runs inline.
void parallel_for_each(std::size_t n, const std::function<void(std::size_t)>& body);

/// Runs body(begin, end) on the chunks [k chunk, min((k+1) chunk, n)) of [0, n), in parallel:
/// for loops whose every index writes only its own outputs (per element, per particle), whose
/// results therefore do not depend on the chunks. n <= chunk runs body(0, n) inline.
void parallel_chunks(std::size_t n, std::size_t chunk,
                     const std::function<void(std::size_t, std::size_t)>& body);

/// Elements per chunk of the per-element refresh loops (parallel_chunks): loops shorter than this
/// run inline, as before.
constexpr std::size_t refresh_chunk = 1024;

} // namespace mesowall::dpd
