/// @file runner.cc
/// @brief Runs the models of a case, maps their tables to the output contract, compares every
/// pair and writes DIR/<case>/ atomically.

#include "mesowall/compare/runner.h"

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/summary.h"
#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/membrane.h"
#include "mesowall/continuum/thick_wall.h"
#include "mesowall/dpd/run.h"

#include <mpi.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Where the DPD run of a case stages its VTK series (particles_NNNN.vtu, bonds_NNNN.vtp, *.pvd)
/// until write_case_outputs() moves it to <out>/<case>/vtk.
fs::path dpd_vtk_staging(const std::string& out_dir, const std::string& name) {
  return fs::path(out_dir) / ("." + name + ".vtk-" + std::to_string(::getpid()));
}

/// Loads in the SPEC unit (kPa or mN) of the reported steps.
std::vector<double> case_loads(const Case& c) {
  return c.loads();
}

continuum::GohMembraneLaw goh_law(const Case& c) {
  return continuum::GohMembraneLaw(continuum::GohMaterial(c.goh_parameters()), c.geometry.thickness,
                                   c.is_tube() ? continuum::GohMembraneLaw::Frame::tube
                                               : continuum::GohMembraneLaw::Frame::sheet);
}

/// The membrane equations along the case's load path with any law (loads of the axial-force
/// protocol are end-ring forces of the open tube, as applied in the DPD run).
Table membrane_sweep(const Case& c, const continuum::MembraneLaw& law) {
  const double R = c.geometry.radius, H = c.geometry.thickness;
  const auto loads = case_loads(c);
  if (!c.is_tube())
    return continuum::sweep_sheet(law, c.geometry.width, c.geometry.length, H, loads);
  if (c.loading.protocol == Protocol::axial_force)
    return continuum::sweep_tube_axial_force(law, R, H, c.loading.fixed_pressure_kPa, loads, false);
  return continuum::sweep_tube_pressure(law, R, H, loads, c.loading.axial_stretch, false);
}

int column_or(const Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (int k = t.find(n); k >= 0)
      return k;
  return -1;
}

void fill_steps(ModelResult& r) {
  r.n_steps = static_cast<int>(r.table.rows.size());
}

ModelResult run_membrane(const Case& c) {
  ModelResult r;
  r.model = Model::membrane;
  const auto law = goh_law(c);
  r.table = to_output_contract(c, r.model, membrane_sweep(c, law));
  fill_steps(r);
  return r;
}

ModelResult run_thickwall(const Case& c) {
  ModelResult r;
  r.model = Model::thickwall;
  if (!c.is_tube()) {
    r.status = "not_applicable";
    r.message = "thick-wall reference exists for tubes only";
    return r;
  }
  continuum::ThickWallTube tw(continuum::GohMaterial(c.goh_parameters()), c.geometry.radius,
                              c.geometry.thickness, c.continuum.thick_wall_points);
  r.n_quadrature_points = tw.n_points();
  Table t = c.loading.protocol == Protocol::axial_force
                ? tw.sweep_axial_force(c.loading.fixed_pressure_kPa, case_loads(c), false)
                : tw.sweep_pressure(case_loads(c), c.loading.axial_stretch, false);
  r.table = to_output_contract(c, r.model, std::move(t));
  fill_steps(r);
  return r;
}

ModelResult run_cauchy_born(const Case& c) {
  ModelResult r;
  r.model = Model::cauchy_born;
  CauchyBornMembrane law(c);
  r.n_particles = law.n_particles();
  r.table = to_output_contract(c, r.model, membrane_sweep(c, law));
  fill_steps(r);
  return r;
}

ModelResult run_dpd(const Case& c, const std::string& vtk_directory = {}) {
  ModelResult r;
  r.model = Model::dpd;
  dpd::RunOptions o;
  o.throw_on_failure = false;
  o.vtk_directory = vtk_directory; // empty: no VTK output
  const dpd::DpdRun run = dpd::run_quasi_static(c.to_scene_config(), o);
  r.n_particles = run.n_particles;
  const int np = c.n_preload_steps();
  Table raw;
  raw.columns = run.table.columns;
  for (std::size_t i = static_cast<std::size_t>(np); i < run.table.rows.size(); ++i)
    raw.rows.push_back(run.table.rows[i]);
  for (std::size_t i = static_cast<std::size_t>(np); i < run.iterations_per_step.size(); ++i)
    r.iterations.push_back(run.iterations_per_step[i]);
  // The load column from the case's reported loads (row k <-> load k).
  const auto loads = case_loads(c);
  const std::string want = c.loading.protocol == Protocol::pressure ? "P_kPa" : "F_mN";
  Table t;
  t.columns.push_back(want);
  for (const auto& col : raw.columns)
    if (col != want)
      t.columns.push_back(col);
  for (std::size_t k = 0; k < raw.rows.size() && k < loads.size(); ++k) {
    std::vector<double> row{loads[k]};
    for (std::size_t j = 0; j < raw.columns.size(); ++j)
      if (raw.columns[j] != want)
        row.push_back(raw.rows[k][j]);
    t.add_row(std::move(row));
  }
  r.table = to_output_contract(c, r.model, std::move(t));
  fill_steps(r);
  if (!run.completed) {
    r.status = "failed";
    r.message =
        "DPD run stopped after " + std::to_string(r.n_steps) + " reported steps: " + run.failure;
  }
  return r;
}

ModelResult run_fe(const Case& c) {
  ModelResult r;
  r.model = Model::fe;
  int mpi = 0;
  MPI_Initialized(&mpi);
  if (!mpi) {
    r.status = "unavailable";
    r.message = "MPI is not initialised (the FE runs inside the mesowall program)";
    return r;
  }
  namespace fe = continuum::fe;
  fe::FeSolverOptions opt;
  opt.degree = c.continuum.fe_degree;
  opt.bulk_modulus_ratio = c.continuum.fe_bulk_ratio;
  const int scale = 1 << c.continuum.fe_refinement;
  fe::FeRun run;
  if (c.is_tube()) {
    fe::FeTubeProblem p;
    p.material = c.goh_parameters();
    p.R = c.geometry.radius;
    p.H = c.geometry.thickness;
    p.refinement = c.continuum.fe_refinement;
    p.n_radial = c.continuum.fe_n_radial_cells * scale;
    p.n_circumferential = c.continuum.fe_n_circumferential_cells * scale;
    p.options = opt;
    if (c.loading.protocol == Protocol::axial_force) {
      // The FE prescribes the closed-vessel force f; the case ramps the end-ring force N of
      // the open tube. f = N − π r_in² P with r_in from the exact thick-wall solution, and the
      // FE's own wall resultant becomes the load column below.
      continuum::ThickWallTube tw(continuum::GohMaterial(c.goh_parameters()), p.R, p.H,
                                  c.continuum.thick_wall_points);
      p.axial_mode = fe::AxialMode::force;
      p.sweep = fe::TubeSweep::axial_force;
      p.pressure_kPa = c.loading.fixed_pressure_kPa;
      for (double N : case_loads(c))
        p.loads.push_back(tw.solve_wall_force(N, p.pressure_kPa).axial_force_closed);
    } else {
      p.axial_mode = c.loading.axial_stretch > 0 ? fe::AxialMode::stretch : fe::AxialMode::open;
      p.lambda_z = c.loading.axial_stretch > 0 ? c.loading.axial_stretch : 1.0;
      p.sweep = fe::TubeSweep::pressure;
      p.loads = case_loads(c);
    }
    run = fe::solve_tube(p, MPI_COMM_WORLD);
    if (c.loading.protocol == Protocol::axial_force) {
      const int w = column_or(run.table, {"wall_axial_force_mN", "axial_force_wall_mN"});
      if (w >= 0)
        for (auto& row : run.table.rows)
          row[0] = row[static_cast<std::size_t>(w)];
    }
  } else {
    fe::FeSheetProblem p;
    p.material = c.goh_parameters();
    p.Lx = c.geometry.width;
    p.Ly = c.geometry.length;
    p.H = c.geometry.thickness;
    p.forces_mN = case_loads(c);
    p.n_cells = c.continuum.fe_n_axial_cells * scale;
    p.options = opt;
    run = fe::solve_sheet(p, MPI_COMM_WORLD);
  }
  r.n_dofs = run.n_dofs;
  r.n_cells = run.n_cells;
  r.iterations = run.newton_iterations;
  r.table = to_output_contract(c, r.model, run.table);
  fill_steps(r);
  r.message = run.linear_solver;
  return r;
}

std::string fmt_seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(s < 10 ? 2 : 1) << s << " s";
  return o.str();
}

} // namespace

const ModelResult* CaseRun::find(Model m) const {
  for (const auto& r : runs)
    if (r.model == m)
      return &r;
  return nullptr;
}

Table to_output_contract(const Case& c, Model m, Table raw) {
  if (raw.columns.empty())
    return raw;
  const std::string load = c.load_column();
  // First column: the load in the case's unit.
  if (raw.columns[0] == "P_kPa" && load == "P_mmHg") {
    raw.columns[0] = "P_mmHg";
    for (auto& row : raw.rows)
      row[0] /= mmHg_in_kPa;
  } else if (raw.columns[0] != load) {
    raw.columns[0] = load;
  }
  if (!c.is_tube())
    return raw;
  // Axial force: closed-vessel f (SPEC §5) or the wall resultant (open-tube end-ring force).
  const int af = raw.find("axial_force_mN");
  if (af < 0)
    return raw;
  const auto a = static_cast<std::size_t>(af);
  if (c.loading.closed_vessel_axial_force) {
    const int closed = raw.find("axial_force_closed_mN");
    if (closed >= 0) {
      for (auto& row : raw.rows)
        row[a] = row[static_cast<std::size_t>(closed)];
    } else if (m != Model::fe) { // the FE's axial_force_mN already is f
      const int rin = raw.find("r_in_mm");
      for (auto& row : raw.rows) {
        const double P = c.loading.protocol == Protocol::pressure
                             ? (load == "P_mmHg" ? row[0] * mmHg_in_kPa : row[0])
                             : c.loading.fixed_pressure_kPa;
        const double r_in = rin >= 0 ? row[static_cast<std::size_t>(rin)] : std::nan("");
        row[a] -= M_PI * r_in * r_in * P;
      }
    }
  } else {
    const int wall = column_or(raw, {"axial_force_wall_mN", "wall_axial_force_mN"});
    if (wall >= 0)
      for (auto& row : raw.rows)
        row[a] = row[static_cast<std::size_t>(wall)];
  }
  return raw;
}

/// CPU time of the calling thread (s).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ModelResult run_model(const Case& c, Model m, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  ModelResult r;
  r.model = m;
  try {
    switch (m) {
    case Model::membrane:
      r = run_membrane(c);
      break;
    case Model::thickwall:
      r = run_thickwall(c);
      break;
    case Model::cauchy_born:
      r = run_cauchy_born(c);
      break;
    case Model::dpd:
      r = run_dpd(c, options.write ? dpd_vtk_staging(options.out_dir, c.name).string() : "");
      break;
    case Model::fe:
      r = run_fe(c);
      break;
    }
  } catch (const std::exception& e) {
    r = ModelResult{};
    r.model = m;
    r.status = "failed";
    r.message = e.what();
  }
  r.wall_seconds = seconds_since(t0);
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

namespace {

/// The models of a case in run order: the reference first, so that pairs are "model against
/// reference" where possible.
std::vector<Model> ordered_models(const Case& c, const RunOptions& options) {
  std::vector<Model> models = options.models.empty() ? c.models : options.models;
  const Model ref = model_from_string(c.comparison.reference);
  if (auto it = std::find(models.begin(), models.end(), ref); it != models.end())
    std::rotate(models.begin(), it, it + 1);
  return models;
}

/// The progress line of one model run.
std::string progress_line(const Case& c, const ModelResult& r) {
  std::ostringstream o;
  o << std::left << std::setw(22) << c.name << " " << std::setw(12) << to_string(r.model) << " "
    << std::setw(15) << r.status << " " << std::right << std::setw(9) << fmt_seconds(r.wall_seconds)
    << " (cpu " << fmt_seconds(r.cpu_seconds) << ")";
  if (r.n_particles)
    o << "  " << r.n_particles << " particles";
  if (r.n_dofs)
    o << "  " << r.n_dofs << " DoFs";
  if (!r.reused_from.empty())
    o << "  (reused: same inputs as " << r.reused_from << ")";
  if (!r.message.empty() && !r.ok())
    o << "  (" << r.message.substr(0, 160) << ")";
  return o.str();
}

/// Pairs, total time and (if asked) the outputs of a case whose models have all run.
void finish_case(CaseRun& out, const RunOptions& options, bool write,
                 std::chrono::steady_clock::time_point started) {
  for (std::size_t i = 0; i < out.runs.size(); ++i)
    for (std::size_t j = i + 1; j < out.runs.size(); ++j) {
      const auto& b = out.runs[i];
      const auto& a = out.runs[j];
      if (a.table.rows.empty() || b.table.rows.empty())
        continue;
      PairComparison p{a.model, b.model, {}};
      try {
        p.difference = compare_tables(a.table, b.table,
                                      {"iterations", "residual", "newton_iterations",
                                       "step_seconds", "P_kPa", "F_mN", "n_evaluations"});
      } catch (const std::exception&) {
        continue;
      }
      out.pairs.push_back(std::move(p));
    }
  out.wall_seconds = 0.0;
  for (const auto& r : out.runs)
    if (r.reused_from.empty())
      out.wall_seconds += r.wall_seconds;
  out.elapsed_seconds = seconds_since(started); // before summary.json is written
  if (options.write && write) {
    out.output_dir = write_case_outputs(out, options.out_dir);
  } else if (options.write) { // a case that is not written: drop its staged DPD VTK series
    std::error_code ec;
    fs::remove_all(dpd_vtk_staging(options.out_dir, out.c.name), ec);
  }
}

} // namespace

CaseRun run_case(const Case& c, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseRun out;
  out.c = c;
  for (Model m : ordered_models(c, options)) {
    ModelResult r = run_model(c, m, options);
    if (options.progress)
      options.progress(progress_line(c, r));
    out.runs.push_back(std::move(r));
  }
  finish_case(out, options, true, t0);
  return out;
}

std::vector<CaseRun> run_cases(const std::vector<Case>& cases, const RunOptions& options,
                               const std::function<void(const CaseRun&)>& on_case) {
  struct Task {
    std::size_t case_index = 0, slot = 0;
    Model model = Model::membrane;
    int duplicate_of = -1; ///< index of the task whose result is reused
  };
  std::vector<CaseRun> runs(cases.size());
  std::vector<Task> tasks;
  std::vector<int> remaining(cases.size(), 0);
  std::vector<std::chrono::steady_clock::time_point> started(cases.size());
  std::vector<bool> case_started(cases.size(), false);
  std::map<std::string, int> first_with_key;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    runs[k].c = cases[k];
    const auto models = ordered_models(cases[k], options);
    runs[k].runs.resize(models.size());
    remaining[k] = static_cast<int>(models.size());
    for (std::size_t j = 0; j < models.size(); ++j) {
      Task t{k, j, models[j], -1};
      const std::string key = model_input_key(cases[k], models[j]);
      if (!key.empty()) {
        auto [it, fresh] = first_with_key.emplace(key, static_cast<int>(tasks.size()));
        if (!fresh)
          t.duplicate_of = it->second;
      }
      tasks.push_back(t);
    }
  }
  // Expected cost: DPD and FE first (long), the algebraic references last.
  // Order: the algebraic references first (milliseconds; they let cases complete early), then
  // the DPD (long); the FE has its own queue on the main thread.
  auto cost_rank = [](Model m) {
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
  };
  std::deque<int> fe_queue, other_queue;
  {
    std::vector<int> order;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i].duplicate_of < 0)
        order.push_back(static_cast<int>(i));
    // Within a kind, the largest first (longest-processing-time scheduling): DPD by
    // estimated particles x load steps, FE by refinement and degree.
    auto size = [&](int i) {
      const Case& c = cases[tasks[i].case_index];
      if (tasks[i].model == Model::fe)
        return std::ldexp(1.0, 3 * c.continuum.fe_refinement) * c.continuum.fe_degree *
               (c.loading.n_steps + 1);
      const double area = c.is_tube() ? 2.0 * M_PI * c.geometry.radius * c.geometry.length
                                      : c.geometry.width * c.geometry.length;
      const double l = c.geometry.l0 / std::ldexp(1.0, c.geometry.refinement);
      return std::pow(area / (l * l), 1.2) * (c.loading.n_steps + 1 + c.n_preload_steps()) /
             std::max(1e-12, std::pow(c.solver.force_tolerance, 0.05));
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const int ra = cost_rank(tasks[a].model), rb = cost_rank(tasks[b].model);
      return ra != rb ? ra < rb : size(a) > size(b);
    });
    for (int i : order)
      (tasks[i].model == Model::fe ? fe_queue : other_queue).push_back(i);
  }
  std::vector<std::vector<int>> duplicates(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].duplicate_of >= 0)
      duplicates[tasks[i].duplicate_of].push_back(static_cast<int>(i));

  std::mutex mutex;           // queues, runs, remaining, progress, on_case
  std::exception_ptr failure; // an I/O failure while writing a case
  auto complete = [&](int ti, ModelResult r) {
    // Called without the lock held; stores r (and its reuses) and finishes complete cases.
    std::vector<std::size_t> finished;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const Task& t = tasks[ti];
      if (options.progress)
        options.progress(progress_line(cases[t.case_index], r));
      for (int d : duplicates[ti]) {
        const Task& td = tasks[d];
        ModelResult copy = r; // equal inputs: the table is already in td's output contract
        copy.reused_from = cases[t.case_index].name;
        if (options.progress)
          options.progress(progress_line(cases[td.case_index], copy));
        runs[td.case_index].runs[td.slot] = std::move(copy);
        if (--remaining[td.case_index] == 0)
          finished.push_back(td.case_index);
      }
      runs[t.case_index].runs[t.slot] = std::move(r);
      if (--remaining[t.case_index] == 0)
        finished.push_back(t.case_index);
    }
    for (std::size_t k : finished) {
      try {
        finish_case(runs[k], options,
                    options.n_written < 0 || static_cast<long>(k) < options.n_written, started[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure)
          failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      runs[k].elapsed_seconds = seconds_since(started[k]);
      if (on_case)
        on_case(runs[k]);
    }
  };
  auto take = [&](bool may_run_fe) -> int {
    std::lock_guard<std::mutex> lock(mutex);
    std::deque<int>* q = nullptr;
    if (may_run_fe && !fe_queue.empty())
      q = &fe_queue;
    else if (!other_queue.empty())
      q = &other_queue;
    if (!q)
      return -1;
    const int ti = q->front();
    q->pop_front();
    const std::size_t k = tasks[ti].case_index;
    if (!case_started[k]) {
      case_started[k] = true;
      started[k] = std::chrono::steady_clock::now();
      for (int d : duplicates[ti]) // a reusing case starts when its shared result does
        if (!case_started[tasks[d].case_index]) {
          case_started[tasks[d].case_index] = true;
          started[tasks[d].case_index] = started[k];
        }
    }
    return ti;
  };
  // Cases that are not written (study variants) write no VTK either.
  RunOptions unwritten = options;
  unwritten.write = false;
  auto work = [&](bool main_thread) {
    for (int ti; (ti = take(main_thread)) >= 0;) {
      const Task& t = tasks[ti];
      const bool written =
          options.n_written < 0 || static_cast<long>(t.case_index) < options.n_written;
      complete(ti, run_model(cases[t.case_index], t.model, written ? options : unwritten));
    }
  };
  const int n_threads = options.n_threads > 0 ? options.n_threads : 2;
  std::vector<std::thread> workers;
  for (int i = 1; i < n_threads; ++i)
    workers.emplace_back(work, false);
  work(true);
  for (auto& w : workers)
    w.join();
  // Cases with no unique task (all reused from a case that has finished) are done above; cases
  // with no model at all:
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (runs[k].runs.empty()) {
      finish_case(runs[k], options,
                  options.n_written < 0 || static_cast<long>(k) < options.n_written,
                  std::chrono::steady_clock::now());
      if (on_case)
        on_case(runs[k]);
    }
  if (failure)
    std::rethrow_exception(failure);
  return runs;
}

std::string summary_json(const CaseRun& run) {
  const Case& c = run.c;
  JsonWriter w;
  w.begin_object();
  w.key("case").value(c.name);
  w.key("file").value(c.file);
  w.key("description").value(c.description);
  w.key("load_column").value(c.load_column());
  w.key("geometry").value(c.is_tube() ? "tube" : "sheet");
  w.key("matrix_model")
      .value(c.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean");
  w.key("wall_seconds").value(run.wall_seconds);
  w.key("elapsed_seconds").value(run.elapsed_seconds);
  double cpu = 0.0;
  for (const auto& r : run.runs)
    if (r.reused_from.empty())
      cpu += r.cpu_seconds;
  w.key("cpu_seconds").value(cpu);
  w.key("models").begin_object();
  for (const auto& r : run.runs) {
    w.key(to_string(r.model)).begin_object();
    w.key("status").value(r.status);
    if (!r.message.empty())
      w.key("message").value(r.message);
    w.key("csv").value(r.table.rows.empty() ? "" : to_string(r.model) + ".csv");
    // A reused result cost this case nothing; its own run's time is kept beside it.
    w.key("wall_seconds").value(r.reused_from.empty() ? r.wall_seconds : 0.0);
    w.key("cpu_seconds").value(r.reused_from.empty() ? r.cpu_seconds : 0.0);
    if (!r.reused_from.empty()) {
      w.key("reused_from").value(r.reused_from);
      w.key("original_wall_seconds").value(r.wall_seconds);
    }
    if (r.n_particles)
      w.key("n_particles").value(r.n_particles);
    if (r.n_dofs)
      w.key("n_dofs").value(r.n_dofs);
    if (r.n_cells)
      w.key("n_cells").value(r.n_cells);
    if (r.n_quadrature_points)
      w.key("n_quadrature_points").value(r.n_quadrature_points);
    w.key("n_steps").value(r.n_steps);
    if (!r.iterations.empty()) {
      long total = 0;
      for (int k : r.iterations)
        total += k;
      w.key(r.model == Model::fe ? "newton_iterations" : "iterations").value(r.iterations);
      w.key("total_iterations").value(total);
    }
    w.end_object();
  }
  w.end_object();

  // Per-pair differences.
  w.key("comparisons").begin_array();
  for (const auto& p : run.pairs) {
    w.begin_object();
    w.key("model").value(to_string(p.a));
    w.key("reference").value(to_string(p.b));
    w.key("load_column").value(p.difference.load_column);
    w.key("load_range").value(std::vector<double>{p.difference.load_min, p.difference.load_max});
    w.key("quantities").begin_object();
    for (const auto& q : p.difference.quantities) {
      w.key(q.quantity).begin_object();
      w.key("max_abs").value(q.max_abs);
      w.key("max_rel").value(q.max_rel);
      w.key("max_rel_to_range").value(q.range > 0 ? q.max_abs / q.range : std::nan(""));
      w.key("load_at_max_abs").value(q.load_at_max_abs);
      w.key("n_points").value(q.n_points);
      w.end_object();
    }
    w.end_object();
    w.end_object();
  }
  w.end_array();

  // Tolerance checks against the case's reference (informative; the tests decide).
  w.key("tolerance").begin_object();
  w.key("reference").value(c.comparison.reference);
  w.key("relative").value(c.comparison.relative_tolerance);
  w.key("absolute").value(c.comparison.absolute_tolerance);
  w.key("checks").begin_array();
  std::vector<std::pair<std::string, bool>> quantities;
  try {
    quantities = compared_quantities(c);
  } catch (const std::exception&) {
  }
  const Model ref = model_from_string(c.comparison.reference);
  for (const auto& p : run.pairs) {
    if (p.b != ref)
      continue;
    for (const auto& [name, by_range] : quantities) {
      const QuantityDifference* q = p.difference.find(name);
      if (!q)
        continue;
      const double err =
          by_range ? (q->range > 0 ? q->max_abs / q->range : q->max_abs) : q->max_rel;
      const bool pass =
          err <= c.comparison.relative_tolerance ||
          (c.comparison.absolute_tolerance > 0 && q->max_abs <= c.comparison.absolute_tolerance);
      w.begin_object();
      w.key("model").value(to_string(p.a));
      w.key("quantity").value(name);
      w.key("error").value(err);
      w.key("normalised_by").value(by_range ? "range" : "value");
      w.key("pass").value(pass);
      w.end_object();
    }
  }
  w.end_array();
  w.end_object();
  w.end_object();
  return w.str();
}

std::string write_case_outputs(const CaseRun& run, const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / run.c.name;
  const fs::path tmp =
      fs::path(out_dir) / ("." + run.c.name + ".tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec)
    throw std::runtime_error("cannot create " + tmp.string() + ": " + ec.message());
  for (const auto& r : run.runs)
    if (!r.table.rows.empty())
      r.table.write_csv((tmp / (to_string(r.model) + ".csv")).string());
  write_file_atomically((tmp / "summary.json").string(), summary_json(run));
  // The DPD run's VTK series (staged by run_model), if any, goes to <case>/vtk.
  if (const fs::path vtk = dpd_vtk_staging(out_dir, run.c.name); fs::exists(vtk)) {
    fs::rename(vtk, tmp / "vtk", ec);
    if (ec)
      throw std::runtime_error("cannot move " + vtk.string() + " to " + (tmp / "vtk").string() +
                               ": " + ec.message());
  }
  // Replace the previous results of this case in one step (as far as the file system allows).
  const fs::path old =
      fs::path(out_dir) / ("." + run.c.name + ".old-" + std::to_string(::getpid()));
  if (fs::exists(dir)) {
    fs::remove_all(old, ec);
    fs::rename(dir, old, ec);
    if (ec)
      throw std::runtime_error("cannot move the previous " + dir.string() +
                               " aside: " + ec.message());
  }
  fs::rename(tmp, dir, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + dir.string() + ": " +
                             ec.message());
  fs::remove_all(old, ec);
  return dir.string();
}

} // namespace mesowall::compare
