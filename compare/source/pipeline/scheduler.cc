/// @file scheduler.cc
/// @brief run_cases(): the (case, model) tasks of a batch, their order, the worker threads and
/// the completion of each case.

#include "mesowall/compare/pipeline/scheduler.h"

#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/pipeline/ranks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

namespace mesowall::compare {

namespace {

using Clock = std::chrono::steady_clock;

/// One model of one case.
struct Task {
  std::size_t case_index = 0, slot = 0; ///< the case and the model's place in its run order
  Model model = Model::membrane;
  int duplicate_of = -1;      ///< index of the task whose result is reused
  std::vector<int> reused_by; ///< tasks that reuse this one's result
  std::string origin;         ///< a case on another rank whose equal run this one stands for
};

/// Kinds in start order: the algebraic references first (milliseconds; they let cases complete
/// early), then the DPD (long); the FE has its own queue on the calling thread.
int kind_rank(Model m) {
  switch (m) {
  case Model::membrane:
    return 0;
  case Model::thickwall:
    return 1;
  case Model::cauchy_born:
    return 2;
  case Model::fe:
    return 3;
  case Model::dpd:
    return 4;
  }
  return 5;
}

} // namespace

double expected_cost(const Case& c, Model m) {
  if (m == Model::fe)
    return std::ldexp(1.0, 3 * c.continuum.fe_refinement) * c.continuum.fe_degree *
           (c.loading.n_steps + 1);
  const double area = c.is_tube() ? 2.0 * M_PI * c.geometry.radius * c.geometry.length
                                  : c.geometry.width * c.geometry.length;
  const double l = c.geometry.l0 / std::ldexp(1.0, c.geometry.refinement);
  return std::pow(area / (l * l), 1.2) * (c.loading.n_steps + 1 + c.n_preload_steps()) /
         std::max(1e-12, std::pow(c.solver.force_tolerance, 0.05));
}

namespace {

/// The models of a batch of cases run on a few threads.
class Batch {
 public:
  Batch(const std::vector<Case>& cases, const RunOptions& options,
        const std::function<void(const CaseRun&)>& on_case)
      : cases_(cases)
      , options_(options)
      , on_case_(on_case)
      , runs_(cases.size())
      , remaining_(cases.size(), 0)
      , started_(cases.size())
      , case_started_(cases.size(), false) {
    make_tasks();
    fill_queues();
    unwritten_ = options;
    unwritten_.write = false; // cases that are not written write no VTK either
  }

  std::vector<CaseRun> run() {
    const int n_threads = options_.n_threads > 0 ? options_.n_threads : 2;
    std::vector<std::thread> workers;
    for (int i = 1; i < n_threads; ++i)
      workers.emplace_back([this] { work(false); });
    work(true);
    for (auto& w : workers)
      w.join();
    finish_cases_without_models();
    if (failure_)
      std::rethrow_exception(failure_);
    return std::move(runs_);
  }

 private:
  bool written(std::size_t k) const {
    return options_.n_written < 0 || static_cast<long>(k) < options_.n_written;
  }

  /// One task per (case, model); a model whose inputs equal an earlier task's reuses it.
  void make_tasks() {
    std::map<std::string, int> first_with_key;
    for (std::size_t k = 0; k < cases_.size(); ++k) {
      runs_[k].c = cases_[k];
      const auto models = ordered_models(cases_[k], options_);
      runs_[k].runs.resize(models.size());
      remaining_[k] = static_cast<int>(models.size());
      for (std::size_t j = 0; j < models.size(); ++j) {
        Task t{k, j, models[j], -1, {}, {}};
        const std::string key = model_input_key(cases_[k], models[j]);
        if (!key.empty()) {
          auto [it, fresh] = first_with_key.emplace(key, static_cast<int>(tasks_.size()));
          if (fresh)
            t.origin = outside_origin(key, cases_[k].name);
          else {
            t.duplicate_of = it->second;
            tasks_[static_cast<std::size_t>(it->second)].reused_by.push_back(
                static_cast<int>(tasks_.size()));
          }
        }
        tasks_.push_back(std::move(t));
      }
    }
  }

  /// The case on another rank that first ran the inputs `key` (empty: none, or this case).
  std::string outside_origin(const std::string& key, const std::string& name) const {
    const auto it = options_.first_case_with_key.find(key);
    return it == options_.first_case_with_key.end() || it->second == name ? "" : it->second;
  }

  /// The tasks that run, by kind and then largest first; the FE ones in their own queue.
  void fill_queues() {
    std::vector<int> order;
    for (std::size_t i = 0; i < tasks_.size(); ++i)
      if (tasks_[i].duplicate_of < 0)
        order.push_back(static_cast<int>(i));
    auto cost = [&](int i) { return expected_cost(cases_[task(i).case_index], task(i).model); };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const int ra = kind_rank(task(a).model), rb = kind_rank(task(b).model);
      return ra != rb ? ra < rb : cost(a) > cost(b);
    });
    for (int i : order)
      (task(i).model == Model::fe ? fe_queue_ : other_queue_).push_back(i);
  }

  const Task& task(int i) const { return tasks_[static_cast<std::size_t>(i)]; }

  /// The next task for a thread (the calling thread takes the FE first); -1 when none is left.
  int take(bool may_run_fe) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::deque<int>* q = may_run_fe && !fe_queue_.empty() ? &fe_queue_
                         : !other_queue_.empty()          ? &other_queue_
                                                          : nullptr;
    if (!q)
      return -1;
    const int ti = q->front();
    q->pop_front();
    mark_started(task(ti).case_index, Clock::now());
    for (int d : task(ti).reused_by) // a reusing case starts when its shared result does
      mark_started(task(d).case_index, started_[task(ti).case_index]);
    return ti;
  }

  void mark_started(std::size_t k, Clock::time_point t) {
    if (!case_started_[k]) {
      case_started_[k] = true;
      started_[k] = t;
    }
  }

  void work(bool main_thread) {
    for (int ti; (ti = take(main_thread)) >= 0;) {
      const Task& t = task(ti);
      complete(ti, run_model(cases_[t.case_index], t.model,
                             written(t.case_index) ? options_ : unwritten_));
    }
  }

  /// Stores a result in its case and in every case that reuses it, then finishes the cases
  /// that are complete now (outside the lock: writing takes time).
  void complete(int ti, ModelResult r) {
    std::vector<std::size_t> finished;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const Task& t = task(ti);
      r.reused_from = t.origin;
      if (options_.progress)
        options_.progress(progress_line(cases_[t.case_index], r));
      for (int d : t.reused_by) {
        ModelResult copy = r; // equal inputs: the table is already in the output contract
        copy.reused_from = t.origin.empty() ? cases_[t.case_index].name : t.origin;
        if (options_.write && written(t.case_index) && written(task(d).case_index))
          link_staged_outputs(options_.out_dir, t.model, cases_[t.case_index].name,
                              cases_[task(d).case_index].name);
        if (options_.progress)
          options_.progress(progress_line(cases_[task(d).case_index], copy));
        store(task(d), std::move(copy), finished);
      }
      store(t, std::move(r), finished);
    }
    for (std::size_t k : finished)
      finish(k, started_[k]);
  }

  void store(const Task& t, ModelResult r, std::vector<std::size_t>& finished) {
    runs_[t.case_index].runs[t.slot] = std::move(r);
    if (--remaining_[t.case_index] == 0)
      finished.push_back(t.case_index);
  }

  void finish(std::size_t k, Clock::time_point started) {
    try {
      finish_case(runs_[k], options_, written(k), started);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_)
        failure_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (on_case_)
      on_case_(runs_[k]);
  }

  void finish_cases_without_models() {
    for (std::size_t k = 0; k < cases_.size(); ++k)
      if (runs_[k].runs.empty())
        finish(k, Clock::now());
  }

  const std::vector<Case>& cases_;
  const RunOptions& options_;
  RunOptions unwritten_;
  const std::function<void(const CaseRun&)>& on_case_;
  std::vector<CaseRun> runs_;
  std::vector<Task> tasks_;
  std::vector<int> remaining_; ///< per case: models not yet stored
  std::vector<Clock::time_point> started_;
  std::vector<bool> case_started_;
  std::deque<int> fe_queue_, other_queue_;
  std::mutex mutex_;           ///< queues, runs, remaining, progress, on_case
  std::exception_ptr failure_; ///< an I/O failure while writing a case
};

} // namespace

std::vector<CaseRun> run_cases(const std::vector<Case>& cases, const RunOptions& options,
                               const std::function<void(const CaseRun&)>& on_case) {
  if (options.across_ranks && world_size() > 1)
    return run_cases_across_ranks(cases, options, on_case);
  return Batch(cases, options, on_case).run();
}

} // namespace mesowall::compare
