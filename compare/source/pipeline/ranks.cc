/// @file ranks.cc
/// @brief run_cases_across_ranks(): work items, their assignment to the MPI ranks, each rank's
/// batch, and the gathering of the runs (their byte encoding).

#include "mesowall/compare/pipeline/ranks.h"

#include "mesowall/compare/pipeline/cache_key.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace {

/// Appends plain values to a byte string.
class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v)
      put(x);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what a Writer wrote, in the same order.
class Reader {
 public:
  explicit Reader(const std::string& bytes)
      : bytes_(bytes) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::memcpy(&v, take(sizeof v), sizeof v);
  }
  void get(std::string& s) {
    const std::size_t n = count();
    s.assign(take(n), n);
  }
  template <class T>
  void get(std::vector<T>& v) {
    v.resize(count());
    for (auto& x : v)
      get(x);
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::size_t count() {
    std::uint64_t n = 0;
    get(n);
    return static_cast<std::size_t>(n);
  }
  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_)
      throw std::runtime_error("the runs gathered from the ranks end early");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

void put_result(Writer& w, const ModelResult& r) {
  w.put(static_cast<int>(r.model));
  w.put(r.status);
  w.put(r.message);
  w.put(r.table.columns);
  w.put(r.table.rows);
  w.put(r.wall_seconds);
  w.put(r.cpu_seconds);
  w.put(r.n_particles);
  w.put(r.n_dofs);
  w.put(r.n_cells);
  w.put(r.n_quadrature_points);
  w.put(r.n_steps);
  w.put(r.iterations);
  w.put(r.binding_slip);
  w.put(r.binding_slip_ratio);
  w.put(r.binding_stiffness);
  w.put(r.binding_raises);
  w.put(r.warning);
  w.put(r.reused_from);
}

ModelResult get_result(Reader& in) {
  ModelResult r;
  int model = 0;
  in.get(model);
  r.model = static_cast<Model>(model);
  in.get(r.status);
  in.get(r.message);
  in.get(r.table.columns);
  in.get(r.table.rows);
  in.get(r.wall_seconds);
  in.get(r.cpu_seconds);
  in.get(r.n_particles);
  in.get(r.n_dofs);
  in.get(r.n_cells);
  in.get(r.n_quadrature_points);
  in.get(r.n_steps);
  in.get(r.iterations);
  in.get(r.binding_slip);
  in.get(r.binding_slip_ratio);
  in.get(r.binding_stiffness);
  in.get(r.binding_raises);
  in.get(r.warning);
  in.get(r.reused_from);
  return r;
}

/// The union-find root of item k.
std::size_t root(std::vector<std::size_t>& parent, std::size_t k) {
  while (parent[k] != k)
    k = parent[k] = parent[parent[k]];
  return k;
}

/// Every rank's string on every rank (MPI_Allgatherv).
std::vector<std::string> gather_on_all(const std::string& mine) {
  const int n = world_size();
  long long length = static_cast<long long>(mine.size());
  std::vector<long long> lengths(static_cast<std::size_t>(n));
  MPI_Allgather(&length, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
  std::vector<int> counts(lengths.begin(), lengths.end()), offsets(counts.size(), 0);
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::string all(static_cast<std::size_t>(offsets.back() + counts.back()), '\0');
  MPI_Allgatherv(mine.data(), counts[static_cast<std::size_t>(world_rank())], MPI_CHAR, all.data(),
                 counts.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < counts.size(); ++r)
    out.push_back(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(counts[r])));
  return out;
}

/// Input key -> the first case of the batch with that model input (what run_cases() on one rank
/// reuses).
std::map<std::string, std::string> first_case_with_key(const std::vector<Case>& cases,
                                                       const RunOptions& options) {
  std::map<std::string, std::string> first;
  for (const auto& c : cases)
    for (Model m : ordered_models(c, options))
      if (const std::string key = model_input_key(c, m); !key.empty())
        first.emplace(key, c.name);
  return first;
}

/// The cases of this rank (in the batch's order) and their options.
struct RankBatch {
  std::vector<std::size_t> index; ///< into the batch
  std::vector<Case> cases;
  RunOptions options;
  double cost = 0.0;
};

RankBatch rank_batch(const std::vector<Case>& cases, const RunOptions& options) {
  const auto items = work_items(cases, options);
  std::vector<double> costs;
  for (const auto& item : items)
    costs.push_back(item_cost(cases, item, options));
  const std::vector<int> rank_of = assign_to_ranks(costs, world_size());
  RankBatch b;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (rank_of[i] == world_rank()) {
      b.index.insert(b.index.end(), items[i].begin(), items[i].end());
      b.cost += costs[i];
    }
  std::sort(b.index.begin(), b.index.end());
  b.options = options;
  b.options.across_ranks = false;
  b.options.rank_alone = true;
  b.options.first_case_with_key = first_case_with_key(cases, options);
  b.options.n_written = 0;
  for (std::size_t k : b.index) {
    b.cases.push_back(cases[k]);
    if (options.n_written < 0 || static_cast<long>(k) < options.n_written)
      ++b.options.n_written; // the written cases come first, on every rank as in the batch
  }
  return b;
}

/// This rank's runs (with their places in the batch) and its error (empty: none), encoded.
std::string run_rank_batch(const RankBatch& b, const std::function<void(const CaseRun&)>& on_case) {
  Writer w;
  std::string error;
  std::vector<CaseRun> runs;
  try {
    runs = run_cases(b.cases, b.options, on_case);
  } catch (const std::exception& e) {
    error = e.what();
  }
  w.put(error);
  w.put(static_cast<std::uint64_t>(runs.size()));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    w.put(static_cast<std::uint64_t>(b.index[k]));
    w.put(encode_run(runs[k]));
  }
  return w.bytes();
}

std::string case_list(const RankBatch& b) {
  std::ostringstream s;
  s << b.cases.size() << " of the cases, about " << static_cast<long>(b.cost + 0.5)
    << " s of models:";
  for (const auto& c : b.cases)
    s << " " << c.name;
  return s.str();
}

} // namespace

int world_rank() {
  int initialised = 0, finalised = 0, rank = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised)
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  int initialised = 0, finalised = 0, size = 1;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised)
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

std::vector<std::vector<std::size_t>> work_items(const std::vector<Case>& cases,
                                                 const RunOptions& options) {
  std::vector<std::size_t> parent(cases.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::map<std::string, std::size_t> first;
  for (std::size_t k = 0; k < cases.size(); ++k)
    for (Model m : ordered_models(cases[k], options))
      if (m == Model::dpd || m == Model::fe)
        if (const std::string key = model_input_key(cases[k], m); !key.empty()) {
          const auto [it, fresh] = first.emplace(key, k);
          if (!fresh) // the lower root stays: an item is named by its first case
            parent[std::max(root(parent, k), root(parent, it->second))] =
                std::min(root(parent, k), root(parent, it->second));
        }
  std::map<std::size_t, std::vector<std::size_t>> by_root;
  for (std::size_t k = 0; k < cases.size(); ++k)
    by_root[root(parent, k)].push_back(k);
  std::vector<std::vector<std::size_t>> items;
  for (auto& [r, item] : by_root)
    items.push_back(std::move(item));
  return items;
}

double item_cost(const std::vector<Case>& cases, const std::vector<std::size_t>& item,
                 const RunOptions& options) {
  // Seconds per unit of expected_cost(), fitted on the models of `verify --quick` (one core).
  constexpr double dpd_seconds = 2.5e-4, fe_seconds = 0.1, reference_seconds = 0.05;
  std::map<std::string, bool> seen;
  double total = 0.0;
  for (std::size_t k : item)
    for (Model m : ordered_models(cases[k], options)) {
      const std::string key = model_input_key(cases[k], m);
      if (!key.empty() && !seen.emplace(key, true).second)
        continue;
      total += m == Model::dpd  ? dpd_seconds * expected_cost(cases[k], m)
               : m == Model::fe ? fe_seconds * expected_cost(cases[k], m)
                                : reference_seconds;
    }
  return total;
}

std::vector<int> assign_to_ranks(const std::vector<double>& costs, int n_ranks) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<std::size_t>(std::max(1, n_ranks)), 0.0);
  std::vector<int> rank_of(costs.size(), 0);
  for (std::size_t i : order) {
    const auto least = std::min_element(load.begin(), load.end()) - load.begin();
    rank_of[i] = static_cast<int>(least);
    load[static_cast<std::size_t>(least)] += costs[i];
  }
  return rank_of;
}

std::string encode_run(const CaseRun& run) {
  Writer w;
  w.put(static_cast<std::uint64_t>(run.runs.size()));
  for (const auto& r : run.runs)
    put_result(w, r);
  w.put(run.wall_seconds);
  w.put(run.elapsed_seconds);
  w.put(run.output_dir);
  return w.bytes();
}

CaseRun decode_run(const Case& c, const std::string& bytes) {
  Reader in(bytes);
  CaseRun run;
  run.c = c;
  std::uint64_t n = 0;
  in.get(n);
  for (std::uint64_t k = 0; k < n; ++k)
    run.runs.push_back(get_result(in));
  in.get(run.wall_seconds);
  in.get(run.elapsed_seconds);
  in.get(run.output_dir);
  run.pairs = compare_pairs(run.runs);
  return run;
}

long sum_over_ranks(long n) {
  if (world_size() == 1)
    return n;
  long total = 0;
  MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

std::vector<CaseRun> run_cases_across_ranks(const std::vector<Case>& cases,
                                            const RunOptions& options,
                                            const std::function<void(const CaseRun&)>& on_case) {
  const int rank = world_rank(), n_ranks = world_size();
  const std::string tag = "rank " + std::to_string(rank) + "/" + std::to_string(n_ranks) + ": ";
  RankBatch b = rank_batch(cases, options);
  if (options.progress) {
    b.options.progress = [&options, tag](const std::string& s) { options.progress(tag + s); };
    options.progress(tag + case_list(b));
  }
  const std::vector<std::string> parts = gather_on_all(run_rank_batch(b, on_case));
  if (rank == 0 && options.progress)
    options.progress("gathering the runs of " + std::to_string(cases.size()) + " cases from " +
                     std::to_string(n_ranks) + " ranks");
  std::vector<CaseRun> runs(cases.size());
  std::vector<bool> got(cases.size(), false);
  std::string errors;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    Reader in(parts[r]);
    std::string error;
    std::uint64_t n = 0;
    in.get(error);
    in.get(n);
    if (!error.empty())
      errors += (errors.empty() ? "" : "; ") + ("rank " + std::to_string(r) + ": " + error);
    for (std::uint64_t i = 0; i < n; ++i) {
      std::uint64_t k = 0;
      std::string bytes;
      in.get(k);
      in.get(bytes);
      runs.at(k) = decode_run(cases[k], bytes);
      got[k] = true;
    }
  }
  if (!errors.empty())
    throw std::runtime_error(errors);
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (!got[k])
      throw std::logic_error("run_cases_across_ranks: no rank ran " + cases[k].name);
  return runs;
}

} // namespace mesowall::compare
