/// @file model_run.cc
/// @brief run_model(): the adapter of the model, timed, with failures turned into a status.

#include "mesowall/compare/pipeline/model_run.h"

#include "adapters.h"
#include "mesowall/compare/pipeline/outputs.h"

#include <time.h>

#include <chrono>

namespace mesowall::compare {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

ModelResult run_adapter(const Case& c, Model m, const RunOptions& options) {
  switch (m) {
  case Model::membrane:
    return adapters::membrane(c);
  case Model::thickwall:
    return adapters::thick_wall(c);
  case Model::cauchy_born:
    return adapters::cauchy_born(c);
  case Model::dpd:
  case Model::fe: {
    const std::string vtk = options.write ? vtk_staging(options.out_dir, c.name, m).string() : "";
    return m == Model::dpd ? adapters::dpd(c, vtk) : adapters::fe(c, vtk, options.rank_alone);
  }
  }
  throw std::logic_error("run_model: unknown model");
}

} // namespace

ModelResult run_model(const Case& c, Model m, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  ModelResult r;
  try {
    r = run_adapter(c, m, options);
  } catch (const std::exception& e) {
    r = ModelResult{};
    r.status = "failed";
    r.message = e.what();
  }
  r.model = m;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

} // namespace mesowall::compare
