/// @file bench_dpd.cc
/// @brief Google Benchmarks of the DPD engine (docs/dpd-engine.md "Speed"): per-term force
/// evaluations, the thickness/coefficient refresh, a full step with every term of the case on
/// (refresh + forces + a damped explicit update), the velocity-Verlet step, on the table-2 sheet
/// (~5.7k particles) and the table-1 tube (520 particles); and the wall time of one quasi-static
/// pressure sweep of the table-1 tube (0-20 kPa, 21 load steps, Newton).
///
/// Counter `particle_steps_per_s` = particles x iterations / CPU second (one core: every
/// benchmark is single threaded, dpd::set_threads(1)), except the threaded_* benchmarks: the
/// threaded step, forces, refresh and Hessian of >= 10^4-particle scenes on 1 and 2 threads
/// (argument), in wall-clock time, with a table of their speed-ups at the end of the output.
/// Run with `--benchmark_repetitions=5 --benchmark_report_aggregates_only=true` on a shared
/// machine and read the minimum/median.
#include "bench_support.h"

#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/solvers/velocity_verlet.h>
#include <mesowall/dpd/threads.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <benchmark/benchmark.h>

#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mesowall::dpd;

namespace {

/// The configuration of a paper mesh with the two-fibre parameters of tables 1-2.
SceneConfig paper_config(const std::string& mesh_name, MatrixConfig::Model model) {
  for (const auto& pm : mesh::paper_meshes()) {
    if (pm.name != mesh_name)
      continue;
    SceneConfig c;
    c.name = mesh_name;
    c.geometry = pm.geometry;
    c.fibres = pm.fibres;
    c.fibres.diagonal = {996.6, 524.6};
    c.matrix.model = model;
    c.matrix.mu0 = 7.64;
    c.matrix.l_max_ratio = 5.0;
    c.matrix.pow_exponent = 2.0;
    LoadStep s;
    if (c.geometry.kind == GeometryConfig::Kind::tube)
      s.pressure_kPa = 20.0; // enables luminal_pressure
    else
      s.edge_force_mN = 50.0; // enables edge_forces
    c.load_path = {s};
    return c;
  }
  throw std::runtime_error("bench_dpd: no paper mesh '" + mesh_name + "'");
}

/// paper_config of a mesh enlarged to >= 10^4 particles: the table-2 sheet 1.45 x 1.45 larger
/// (~12k particles), the table-1 tube refined twice and 1.5 x longer (~12k particles).
SceneConfig large_config(const std::string& mesh_name, MatrixConfig::Model model) {
  SceneConfig c = paper_config(mesh_name, model);
  if (c.geometry.kind == GeometryConfig::Kind::tube) {
    c.geometry.refinement = 2;
    c.geometry.length *= 1.5;
  } else {
    c.geometry.width *= 1.45;
    c.geometry.length *= 1.45;
  }
  return c;
}

/// A scene of the case with every term on, in a stretched, slightly perturbed state (fibres in
/// tension, so the exponential branch is exercised), coefficients refreshed there; large: on the
/// mesh of large_config().
Scene loaded_scene(const std::string& mesh_name, MatrixConfig::Model model, bool large = false) {
  Scene s = build_scene(large ? large_config(mesh_name, model) : paper_config(mesh_name, model));
  Positions& x = s.particles.x;
  if (s.config.geometry.kind == GeometryConfig::Kind::tube) {
    x.topRows(2) *= 1.10; // lambda_theta
    x.row(2) *= 1.05;     // lambda_z
  } else {
    x.row(0) *= 1.05;
    x.row(1) *= 1.10;
  }
  mesowall::bench::jitter(x, 0.01 * s.config.geometry.l0);
  if (auto* p = dynamic_cast<LuminalPressure*>(s.find_term("luminal_pressure")))
    p->set_pressure(20.0);
  if (auto* e = dynamic_cast<EdgeForces*>(s.find_term("edge_forces")))
    for (std::size_t g = 0; g < 4; ++g)
      e->set_total_force(g,
                         Eigen::Vector3d::Unit(static_cast<int>(g / 2)) * (g % 2 ? 50.0 : -50.0));
  s.update_state();
  return s;
}

const char* model_name(MatrixConfig::Model m) {
  return m == MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean";
}

void set_rate(benchmark::State& state, Eigen::Index n) {
  state.counters["particles"] = static_cast<double>(n);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

/// add_forces of one term.
void bm_term(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model,
             std::size_t term) {
  Scene s = loaded_scene(mesh_name, model);
  if (term >= s.terms.size()) {
    state.SkipWithError("no such term");
    return;
  }
  state.SetLabel(s.terms[term]->name());
  Positions f = Positions::Zero(3, s.particles.size());
  for (auto _ : state) {
    s.terms[term]->add_forces(s.particles.x, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  set_rate(state, s.particles.size());
}

/// add_hessian of one term into a reused triplet list (what one Newton iteration assembles).
void bm_term_hessian(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model,
                     std::size_t term) {
  Scene s = loaded_scene(mesh_name, model);
  if (term >= s.terms.size() || !s.terms[term]->has_hessian()) {
    state.SkipWithError("no such term or no Hessian");
    return;
  }
  state.SetLabel(s.terms[term]->name());
  Triplets h;
  for (auto _ : state) {
    h.clear();
    s.terms[term]->add_hessian(s.particles.x, h);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
  }
  state.counters["triplets"] = static_cast<double>(h.size());
  set_rate(state, s.particles.size());
}

/// Sparse Hessian of all terms: triplets and SparseMatrix::setFromTriplets.
void bm_hessian(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model) {
  Scene s = loaded_scene(mesh_name, model);
  const Eigen::Index n = 3 * s.particles.size();
  Triplets h;
  Eigen::SparseMatrix<double> k(n, n);
  for (auto _ : state) {
    h.clear();
    for (const auto& t : s.terms)
      if (t->has_hessian())
        t->add_hessian(s.particles.x, h);
    k.setFromTriplets(h.begin(), h.end());
    benchmark::DoNotOptimize(k.valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["triplets"] = static_cast<double>(h.size());
  state.counters["nonzeros"] = static_cast<double>(k.nonZeros());
  set_rate(state, s.particles.size());
}

/// Forces of all terms (no refresh, no energy): one force evaluation.
void bm_forces(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model) {
  Scene s = loaded_scene(mesh_name, model);
  state.SetLabel(s.term_list());
  Positions& f = s.particles.f;
  for (auto _ : state) {
    f.setZero();
    for (const auto& t : s.terms)
      t->add_forces(s.particles.x, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  set_rate(state, s.particles.size());
}

/// Scene::update_state(): thickness field (eqs. 2.4-2.5) and every term's coefficients.
void bm_update_state(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model) {
  Scene s = loaded_scene(mesh_name, model);
  for (auto _ : state) {
    s.update_state();
    benchmark::DoNotOptimize(s.particles.thickness.data());
    benchmark::ClobberMemory();
  }
  set_rate(state, s.particles.size());
}

/// Scene::compute_forces(): forces and total energy of all terms.
void bm_compute_forces(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model) {
  Scene s = loaded_scene(mesh_name, model);
  for (auto _ : state)
    benchmark::DoNotOptimize(s.compute_forces());
  set_rate(state, s.particles.size());
}

/// A full explicit step with every term on: refresh (thickness, coefficients), all forces, damped
/// semi-implicit Euler update of v and x (the work of one FIRE / damped-dynamics iteration), with
/// the kernels of `level` (mesowall/dpd/simd.h; full_step/... runs the default level).
void bm_full_step(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model,
                  simd::Level level) {
  const simd::Level saved = simd::level();
  simd::set_level(level);
  state.SetLabel(simd::name(level));
  Scene s = loaded_scene(mesh_name, model);
  Particles& p = s.particles;
  const double dt = 0.1 * std::sqrt(p.mass.minCoeff() / s.stiffness_bound(p.x));
  const double damp = 0.999;
  const Eigen::Index n = p.size();
  const Positions x0 = p.x;
  long k = 0;
  for (auto _ : state) {
    s.update_state();
    p.f.setZero();
    for (const auto& t : s.terms)
      t->add_forces(p.x, p.f);
    double* v = p.v.data();
    double* x = p.x.data();
    const double* f = p.f.data();
    const double* m = p.mass.data();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = dt / m[i];
      for (int a = 0; a < 3; ++a) {
        v[3 * i + a] = damp * v[3 * i + a] + c * f[3 * i + a];
        x[3 * i + a] += dt * v[3 * i + a];
      }
    }
    benchmark::ClobberMemory();
    if (++k % 2000 == 0) { // stay near the loaded state
      state.PauseTiming();
      p.x = x0;
      p.v.setZero();
      state.ResumeTiming();
    }
  }
  simd::set_level(saved);
  if (!p.x.allFinite())
    state.SkipWithError("non-finite state");
  set_rate(state, n);
}

/// The threaded full step (scene.h "Threads") of a >= 10^4-particle scene on state.range(0)
/// threads (set_threads): refresh, Scene::forces() (the parallel passes), damped update (in
/// parallel chunks); the
/// `part` 1 runs Scene::forces() alone, 2 update_state() alone (serial), to split the step.
/// Wall-clock time (several threads).
void bm_threaded(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model,
                 int part) {
  const int n_threads = static_cast<int>(state.range(0));
  set_threads(n_threads);
  Scene s = loaded_scene(mesh_name, model, true);
  Particles& p = s.particles;
  const double dt = 0.1 * std::sqrt(p.mass.minCoeff() / s.stiffness_bound(p.x));
  const Eigen::Index n = p.size();
  const Positions x0 = p.x;
  long k = 0;
  for (auto _ : state) {
    if (part != 1)
      s.update_state();
    if (part != 2)
      s.forces(p.x, p.f);
    if (part == 0) {
      double* v = p.v.data();
      double* x = p.x.data();
      const double* f = p.f.data();
      const double* m = p.mass.data();
      parallel_chunks(static_cast<std::size_t>(n), refresh_chunk,
                      [&](std::size_t i0, std::size_t i1) {
                        for (std::size_t i = i0; i < i1; ++i) {
                          const double c = dt / m[i];
                          for (std::size_t a = 0; a < 3; ++a) {
                            v[3 * i + a] = 0.999 * v[3 * i + a] + c * f[3 * i + a];
                            x[3 * i + a] += dt * v[3 * i + a];
                          }
                        }
                      });
    }
    benchmark::ClobberMemory();
    if (++k % 2000 == 0) {
      state.PauseTiming();
      p.x = x0;
      p.v.setZero();
      state.ResumeTiming();
    }
  }
  set_threads(1);
  if (!p.x.allFinite())
    state.SkipWithError("non-finite state");
  state.counters["threads"] = n_threads;
  state.counters["blocks"] = s.partition().n_blocks;
  set_rate(state, n);
}

/// Scene::hessian() (the parallel triplet assembly) of a >= 10^4-particle scene on
/// state.range(0) threads.
void bm_threaded_hessian(benchmark::State& state, std::string mesh_name,
                         MatrixConfig::Model model) {
  const int n_threads = static_cast<int>(state.range(0));
  set_threads(n_threads);
  Scene s = loaded_scene(mesh_name, model, true);
  Triplets h;
  for (auto _ : state) {
    s.hessian(s.particles.x, false, h);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
  }
  set_threads(1);
  state.counters["threads"] = n_threads;
  state.counters["triplets"] = static_cast<double>(h.size());
  set_rate(state, s.particles.size());
}

/// The cost of the three barriers of one threaded force evaluation: three empty parallel passes
/// of 23, 11 and 11 tasks (the partition of a ~12k-particle scene) on state.range(0) threads.
void bm_threaded_barriers(benchmark::State& state) {
  const int n_threads = static_cast<int>(state.range(0));
  set_threads(n_threads);
  std::vector<double> sink(64, 0.0);
  for (auto _ : state) {
    for (std::size_t n : {23, 11, 11})
      parallel_for_each(n, [&](std::size_t k) { benchmark::DoNotOptimize(sink[k] += 1.0); });
    benchmark::ClobberMemory();
  }
  set_threads(1);
  state.counters["threads"] = n_threads;
}

/// VelocityVerlet::step() with a coefficient refresh every step and its energy audit.
void bm_verlet_step(benchmark::State& state, std::string mesh_name, MatrixConfig::Model model) {
  Scene s = loaded_scene(mesh_name, model);
  VerletOptions o;
  o.update_state_every = 1;
  o.check_every = 1000000;
  o.drag = 0.0;
  VelocityVerlet vv(s, nullptr, {}, o);
  vv.initialize();
  for (auto _ : state)
    vv.step();
  if (!s.particles.x.allFinite())
    state.SkipWithError("non-finite state");
  set_rate(state, s.particles.size());
}

/// One quasi-static pressure sweep of the table-1 tube: 0-20 kPa in 21 load steps (Newton).
void bm_tube_sweep(benchmark::State& state, MatrixConfig::Model model) {
  SceneConfig c = paper_config("table1_alpha30", model);
  c.load_path.clear();
  for (int k = 0; k <= 20; ++k) {
    LoadStep s;
    s.pressure_kPa = k;
    c.load_path.push_back(s);
  }
  c.solver.method = SolverConfig::Method::newton;
  c.solver.force_tolerance = 1e-8;
  int iterations = 0;
  for (auto _ : state) {
    const DpdRun run = run_quasi_static(c);
    if (!run.completed) {
      state.SkipWithError(run.failure.c_str());
      return;
    }
    iterations = 0;
    for (int it : run.iterations_per_step)
      iterations += it;
    state.counters["particles"] = static_cast<double>(run.n_particles);
  }
  state.counters["newton_iterations"] = iterations;
}

/// Minimum over repetitions: on a shared machine the fastest repetition is the cost.
double minimum(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

void register_all() {
  using M = MatrixConfig::Model;
  const std::string sheet = "table2_alpha30", tube = "table1_alpha30";
  for (M model : {M::wlc_pow, M::neo_hookean}) {
    const std::string tag = std::string("/") + model_name(model);
    for (const auto& [mesh, label] : {std::pair{sheet, "sheet"}, std::pair{tube, "tube"}}) {
      const std::string base = std::string(label) + tag;
      benchmark::RegisterBenchmark(("full_step/" + base).c_str(), bm_full_step, mesh, model,
                                   simd::level())
          ->ComputeStatistics("min", minimum);
      if (simd::level() != simd::Level::baseline)
        benchmark::RegisterBenchmark(("full_step_baseline/" + base).c_str(), bm_full_step, mesh,
                                     model, simd::Level::baseline)
            ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("forces/" + base).c_str(), bm_forces, mesh, model)
          ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("update_state/" + base).c_str(), bm_update_state, mesh, model)
          ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("compute_forces/" + base).c_str(), bm_compute_forces, mesh,
                                   model)
          ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("verlet_step/" + base).c_str(), bm_verlet_step, mesh, model)
          ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("hessian/" + base).c_str(), bm_hessian, mesh, model)
          ->Unit(benchmark::kMicrosecond)
          ->ComputeStatistics("min", minimum);
      const Scene probe = build_scene(paper_config(mesh, model));
      for (std::size_t t = 0; t < probe.terms.size(); ++t) {
        benchmark::RegisterBenchmark(("term/" + base + "/" + std::to_string(t)).c_str(), bm_term,
                                     mesh, model, t)
            ->ComputeStatistics("min", minimum);
        if (probe.terms[t]->has_hessian())
          benchmark::RegisterBenchmark(("term_hessian/" + base + "/" + std::to_string(t)).c_str(),
                                       bm_term_hessian, mesh, model, t)
              ->Unit(benchmark::kMicrosecond)
              ->ComputeStatistics("min", minimum);
      }
    }
    for (const auto& [mesh, label] : {std::pair{sheet, "sheet"}, std::pair{tube, "tube"}}) {
      const std::string base = std::string(label) + "_large" + tag;
      const char* parts[] = {"threaded_step/", "threaded_forces/", "threaded_update_state/"};
      for (int part = 0; part < 3; ++part)
        benchmark::RegisterBenchmark((parts[part] + base).c_str(), bm_threaded, mesh, model, part)
            ->Arg(1)
            ->Arg(2)
            ->UseRealTime()
            ->Unit(benchmark::kMicrosecond)
            ->ComputeStatistics("min", minimum);
      benchmark::RegisterBenchmark(("threaded_hessian/" + base).c_str(), bm_threaded_hessian,
                                   mesh, model)
          ->Arg(1)
          ->Arg(2)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond)
          ->ComputeStatistics("min", minimum);
    }
    if (model == M::wlc_pow)
      benchmark::RegisterBenchmark("threaded_barriers", bm_threaded_barriers)
          ->Arg(1)
          ->Arg(2)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond)
          ->ComputeStatistics("min", minimum);
    benchmark::RegisterBenchmark(("tube_sweep_21_steps" + tag).c_str(), bm_tube_sweep, model)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(2.0);
  }
}

/// The console output plus, at the end, the speed-up of every threaded_* benchmark against its
/// 1-thread run (the "min" aggregate where repetitions ran, else the single run).
class SpeedupReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.run_name.function_name;
      if (name.rfind("threaded_", 0) != 0 || r.error_occurred)
        continue;
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "min")
        continue;
      const std::string args = r.run_name.args;
      const int threads = std::atoi(args.c_str());
      Row& row = rows_[name];
      if (aggregate || !row.from_aggregate[threads]) {
        const double us = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMicrosecond ? 1.0
                                                     : r.time_unit == benchmark::kMillisecond ? 1e3
                                                     : r.time_unit == benchmark::kSecond ? 1e6
                                                                                          : 1e-3);
        if (!aggregate && row.us.count(threads))
          row.us[threads] = std::min(row.us[threads], us);
        else
          row.us[threads] = us;
        row.from_aggregate[threads] = aggregate;
        const auto it = r.counters.find("particles");
        if (it != r.counters.end())
          row.particles = it->second.value;
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (rows_.empty())
      return;
    std::printf("\n%-40s %9s %7s %12s %16s %8s\n", "threaded benchmark", "particles", "threads",
                "us/step", "particle-steps/s", "speed-up");
    for (const auto& [name, row] : rows_)
      for (const auto& [threads, us] : row.us) {
        const auto one = row.us.find(1);
        const double speedup = one != row.us.end() ? one->second / us : 0.0;
        std::printf("%-40s %9.0f %7d %12.1f %16.4g %8.2f\n", name.c_str(), row.particles, threads,
                    us, row.particles / (us * 1e-6), speedup);
      }
  }

 private:
  struct Row {
    double particles = 0.0;
    std::map<int, double> us;
    std::map<int, bool> from_aggregate;
  };
  std::map<std::string, Row> rows_;
};

} // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  set_threads(1); // the threaded_* benchmarks set their own count
  SpeedupReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
