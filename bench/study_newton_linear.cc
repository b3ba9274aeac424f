/// @file study_newton_linear.cc
/// @brief Linear solvers for Newton's tangent on the table-1 tube at refinement 0..L: each
/// candidate factors (or iterates on) the same matrix, and the program prints the analysis,
/// factorization and solve times, the relative residual of the solve, the factor's stored
/// entries and the peak memory the candidate added (VmHWM of a forked child), one row per
/// (level, candidate). The matrix is the symmetric tangent of the free DOFs (every term's
/// add_hessian, the luminal pressure's symmetric part) at a loaded state: the reference tube
/// stretched homogeneously (lambda_theta, lambda_z) under 20 kPa, which has the tension pattern
/// of the loaded sweep. Not a test: a measurement (docs/dpd-quasi-static.md "Linear solver at
/// scale").
///
/// Usage: study_newton_linear [max_level=4] [candidates=all (comma-separated names)] [min_level=0]
///        study_newton_linear sweep LEVEL [cholmod|umfpack|eigen_lu]   (the case's whole sweep)
///        study_newton_linear scene LEVEL   (memory of the scene alone, per particle)
/// The case file: $STUDY_CASE, default cases/tube_a30_neo_hookean.prm (run from the source root).

#include <mesowall/compare/case.h>
#include <mesowall/compare/case_parser.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <unsupported/Eigen/IterativeSolvers>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace mesowall::dpd;
using SpMat = Eigen::SparseMatrix<double>;
/// CPU time of the process (the machine is shared: wall time would measure the neighbours).
struct Clock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }
};

double seconds_since(Clock::time_point t0) {
  return Clock::now() - t0;
}

/// Peak and current resident set (kB) of this process.
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0)
      return std::stol(line.substr(std::string(key).size()));
  return -1;
}

struct Result {
  double analyze_s = NAN, factor_s = NAN, solve_s = NAN, residual = NAN;
  double factor_entries = NAN; // stored entries of the factor(s); iterations for iterative ones
  bool ok = false;
  std::string note;
};

/// The scene of a case file (default: the table-1 alpha = 30 deg neo_hookean tube) at a
/// refinement level, with the case's load path.
std::string case_file = "cases/tube_a30_neo_hookean.prm";
SceneConfig tube_config(int level) {
  const mesowall::compare::Case c = mesowall::compare::parse_case_file(case_file);
  SceneConfig s = c.to_scene_config();
  s.geometry.refinement = level;
  return s;
}

struct System {
  SpMat K;
  Eigen::VectorXd b;
  long n_particles = 0;
};

System loaded_tangent(int level, double lambda_theta, double lambda_z, double p_kPa) {
  Scene scene = build_scene(tube_config(level));
  Positions& x = scene.particles.x;
  const double zmid = 0.5 * (x.row(2).maxCoeff() + x.row(2).minCoeff());
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    x(0, i) *= lambda_theta;
    x(1, i) *= lambda_theta;
    x(2, i) = zmid + lambda_z * (x(2, i) - zmid);
  }
  if (auto* lp = dynamic_cast<LuminalPressure*>(scene.find_term("luminal_pressure")))
    lp->set_pressure(p_kPa);
  scene.update_state();
  scene.compute_forces();
  Constraints cons;
  cons.resize(scene.particles.size());
  pin_rigid_modes(scene, cons);
  const int n_dof = static_cast<int>(3 * scene.particles.size());
  std::vector<int> free_index(n_dof, -1);
  int n_free = 0;
  for (int k = 0; k < n_dof; ++k)
    if (!cons.fixed[k])
      free_index[k] = n_free++;
  Triplets t, r;
  for (const auto& term : scene.terms)
    if (term->has_hessian())
      term->add_hessian(x, t);
  for (const auto& e : t) {
    const int i = free_index[e.row()], j = free_index[e.col()];
    if (i >= 0 && j >= 0)
      r.emplace_back(i, j, e.value());
  }
  System s;
  s.K.resize(n_free, n_free);
  s.K.setFromTriplets(r.begin(), r.end());
  s.K.makeCompressed();
  s.b.resize(n_free);
  for (int k = 0; k < n_dof; ++k)
    if (free_index[k] >= 0)
      s.b[free_index[k]] = scene.particles.f.data()[k];
  s.n_particles = scene.particles.size();
  return s;
}

template <class Solver>
Result direct(const SpMat& K, const Eigen::VectorXd& b, Solver& solver,
              const std::function<double(const Solver&)>& entries) {
  Result r;
  auto t0 = Clock::now();
  solver.analyzePattern(K);
  r.analyze_s = seconds_since(t0);
  t0 = Clock::now();
  solver.factorize(K);
  r.factor_s = seconds_since(t0);
  if (solver.info() != Eigen::Success) {
    r.note = "factorization failed";
    return r;
  }
  t0 = Clock::now();
  Eigen::VectorXd x = solver.solve(b);
  r.solve_s = seconds_since(t0);
  r.residual = (K * x - b).norm() / b.norm();
  r.ok = x.allFinite() && r.residual < 1e-6;
  if (entries)
    r.factor_entries = entries(solver);
  return r;
}

template <class Solver>
Result iterative(const SpMat& K, const Eigen::VectorXd& b, Solver& solver) {
  Result r;
  solver.setTolerance(1e-8);
  solver.setMaxIterations(5000);
  auto t0 = Clock::now();
  solver.compute(K);
  r.factor_s = seconds_since(t0);
  r.analyze_s = 0.0;
  if (solver.info() != Eigen::Success) {
    r.note = "preconditioner failed";
    return r;
  }
  t0 = Clock::now();
  Eigen::VectorXd x = solver.solve(b);
  r.solve_s = seconds_since(t0);
  r.residual = (K * x - b).norm() / b.norm();
  r.factor_entries = static_cast<double>(solver.iterations());
  r.ok = x.allFinite() && r.residual < 1e-6;
  if (!r.ok)
    r.note = "not converged";
  return r;
}

/// CHOLMOD's factor entries: lnz of the simplicial or supernodal factor.
template <class S> double cholmod_entries(const S& s) {
  // const_cast: Eigen exposes the factor only through the non-const cholmod() common object.
  auto& c = const_cast<S&>(s).cholmod();
  return c.lnz;
}

Result run_candidate(const std::string& name, const SpMat& K, const Eigen::VectorXd& b) {
  if (name == "eigen_lu_colamd") {
    Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> s;
    return direct<decltype(s)>(K, b, s, [](const auto& f) {
      return static_cast<double>(f.nnzL() + f.nnzU());
    });
  }
  if (name == "eigen_ldlt_amd") {
    Eigen::SimplicialLDLT<SpMat> s;
    return direct<decltype(s)>(K, b, s, [](const auto& f) {
      return static_cast<double>(f.matrixL().nestedExpression().nonZeros());
    });
  }
  if (name == "umfpack_amd" || name == "umfpack_metis") {
    // The C interface, for the factor's entry counts (Info); Eigen's UmfPackLU calls the same.
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_di_defaults(control);
    control[UMFPACK_IRSTEP] = 0; // as in Newton (solvers/sparse_direct.cc)
    control[UMFPACK_ORDERING] =
        name == "umfpack_metis" ? UMFPACK_ORDERING_METIS : UMFPACK_ORDERING_AMD;
    const int n = static_cast<int>(K.rows());
    Result r;
    void *symbolic = nullptr, *numeric = nullptr;
    auto t0 = Clock::now();
    int st = umfpack_di_symbolic(n, n, K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(),
                                 &symbolic, control, info);
    r.analyze_s = seconds_since(t0);
    t0 = Clock::now();
    if (st == UMFPACK_OK)
      st = umfpack_di_numeric(K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(), symbolic,
                              &numeric, control, info);
    r.factor_s = seconds_since(t0);
    if (st != UMFPACK_OK) {
      r.note = "umfpack status " + std::to_string(st);
      return r;
    }
    r.factor_entries = info[UMFPACK_LNZ] + info[UMFPACK_UNZ];
    Eigen::VectorXd x(n);
    t0 = Clock::now();
    umfpack_di_solve(UMFPACK_A, K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(), x.data(),
                     b.data(), numeric, control, info);
    r.solve_s = seconds_since(t0);
    r.residual = (K * x - b).norm() / b.norm();
    r.ok = x.allFinite() && r.residual < 1e-6;
    umfpack_di_free_symbolic(&symbolic);
    umfpack_di_free_numeric(&numeric);
    return r;
  }
  if (name == "cholmod_ldlt_metis" || name == "cholmod_ldlt_amd") {
    Eigen::CholmodSimplicialLDLT<SpMat, Eigen::Lower> s;
    s.cholmod().nmethods = 1;
    s.cholmod().method[0].ordering = name == "cholmod_ldlt_metis" ? CHOLMOD_METIS : CHOLMOD_AMD;
    s.cholmod().postorder = 1;
    return direct<decltype(s)>(K, b, s, cholmod_entries<decltype(s)>);
  }
  if (name == "cholmod_llt_metis" || name == "cholmod_llt_amd") {
    Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s;
    s.cholmod().nmethods = 1;
    s.cholmod().method[0].ordering = name == "cholmod_llt_metis" ? CHOLMOD_METIS : CHOLMOD_AMD;
    Result r = direct<decltype(s)>(K, b, s, cholmod_entries<decltype(s)>);
    if (!r.ok)
      r.note = "indefinite: LL^T fails";
    return r;
  }
  if (name == "cg_ichol") {
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        s;
    return iterative(K, b, s);
  }
  if (name == "minres_diag") {
    Eigen::MINRES<SpMat, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> s;
    return iterative(K, b, s);
  }
  if (name == "gmres_ilut") {
    Eigen::GMRES<SpMat, Eigen::IncompleteLUT<double>> s;
    s.set_restart(50);
    return iterative(K, b, s);
  }
  if (name == "bicgstab_ilut") {
    Eigen::BiCGSTAB<SpMat, Eigen::IncompleteLUT<double>> s;
    return iterative(K, b, s);
  }
  Result r;
  r.note = "unknown candidate";
  return r;
}

/// Runs one candidate in a forked child (so that each has its own peak-memory figure); the child
/// writes its result as one line to a pipe.
Result run_forked(const std::string& name, const SpMat& K, const Eigen::VectorXd& b,
                  long* extra_kb) {
  int fd[2];
  if (pipe(fd) != 0)
    return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const long rss0 = status_kb("VmRSS:");
    Result r = run_candidate(name, K, b);
    const long hwm = status_kb("VmHWM:");
    std::ostringstream s;
    s.precision(17);
    s << r.analyze_s << ' ' << r.factor_s << ' ' << r.solve_s << ' ' << r.residual << ' '
      << r.factor_entries << ' ' << r.ok << ' ' << (hwm - rss0) << ' '
      << (r.note.empty() ? "-" : r.note) << '\n';
    const std::string line = s.str();
    if (write(fd[1], line.data(), line.size()) < 0)
      _exit(2);
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string line;
  char buf[512];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0)
    line.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Result r;
  std::istringstream in(line);
  in >> r.analyze_s >> r.factor_s >> r.solve_s >> r.residual >> r.factor_entries >> r.ok >>
      *extra_kb;
  std::getline(in, r.note);
  if (line.empty())
    r.note = " (child died)";
  return r;
}

} // namespace

/// The case's whole sweep at one level with one sparse LU: CPU and wall time, peak resident
/// memory, Newton iterations, and the last row's stretches.
int sweep(int level, const std::string& solver) {
  SceneConfig c = tube_config(level);
  c.solver.linear_solver = solver == "eigen_lu"  ? SolverConfig::LinearSolver::eigen_lu
                           : solver == "cholmod" ? SolverConfig::LinearSolver::cholmod
                                                 : SolverConfig::LinearSolver::umfpack;
  const double cpu0 = Clock::now();
  const auto wall0 = std::chrono::steady_clock::now();
  const DpdRun run = run_quasi_static(c);
  const double cpu = Clock::now() - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  int iterations = 0;
  for (int i : run.iterations_per_step)
    iterations += i;
  const long hwm = status_kb("VmHWM:");
  const auto& t = run.table;
  std::printf("sweep level %d solver %s particles %ld cpu_s %.3f wall_s %.3f peak_MB %.1f "
              "kB_per_particle %.2f newton_iterations %d completed %d lambda_theta %.12f "
              "lambda_z %.12f\n",
              level, solver.c_str(), run.n_particles, cpu, wall, hwm / 1024.0,
              static_cast<double>(hwm) / run.n_particles, iterations, run.completed,
              t.column("lambda_theta").back(), t.column("lambda_z").back());
  return run.completed ? 0 : 1;
}

/// Memory of the scene alone (what the explicit step holds): resident set added by building the
/// case's scene at one level and evaluating its forces once, per particle.
int scene_memory(int level) {
  const long rss0 = status_kb("VmRSS:");
  const double t0 = Clock::now();
  Scene scene = build_scene(tube_config(level));
  scene.update_state();
  scene.compute_forces();
  const double t = Clock::now() - t0;
  const long rss = status_kb("VmRSS:");
  std::printf("scene level %d particles %ld build_and_forces_cpu_s %.3f added_MB %.1f "
              "kB_per_particle %.3f\n",
              level, static_cast<long>(scene.particles.size()), t, (rss - rss0) / 1024.0,
              static_cast<double>(rss - rss0) / scene.particles.size());
  return 0;
}

int main(int argc, char** argv) {
  if (const char* f = std::getenv("STUDY_CASE"))
    case_file = f;
  if (argc > 1 && std::string(argv[1]) == "scene")
    return scene_memory(argc > 2 ? std::stoi(argv[2]) : 0);
  if (argc > 1 && std::string(argv[1]) == "sweep")
    return sweep(argc > 2 ? std::stoi(argv[2]) : 0, argc > 3 ? argv[3] : "umfpack");
  const int max_level = argc > 1 ? std::stoi(argv[1]) : 4;
  std::vector<std::string> names = {"eigen_lu_colamd",   "eigen_ldlt_amd",     "umfpack_amd",
                                    "umfpack_metis",     "cholmod_ldlt_amd",   "cholmod_ldlt_metis",
                                    "cholmod_llt_metis", "cg_ichol",           "gmres_ilut",
                                    "bicgstab_ilut",     "minres_diag"};
  if (argc > 2) {
    names.clear();
    std::istringstream in(argv[2]);
    for (std::string s; std::getline(in, s, ',');)
      names.push_back(s);
  }
  std::printf("%-5s %-8s %-8s %-10s %-20s %9s %9s %9s %9s %11s %9s %s\n", "level", "particles",
              "dofs", "nnz(K)", "candidate", "analyze_s", "factor_s", "solve_s", "residual",
              "entries|it", "extra_MB", "note");
  const int min_level = argc > 3 ? std::stoi(argv[3]) : 0;
  for (int level = min_level; level <= max_level; ++level) {
    const System s = loaded_tangent(level, 1.10, 1.0, 20.0);
    for (const auto& name : names) {
      // Skip what is known to be too slow at this size (measured at the smaller levels).
      long extra_kb = -1;
      const Result r = run_forked(name, s.K, s.b, &extra_kb);
      std::printf("%-5d %-8ld %-8ld %-10ld %-20s %9.4f %9.4f %9.4f %9.2e %11.4g %9.1f %s%s\n",
                  level, s.n_particles, static_cast<long>(s.K.rows()),
                  static_cast<long>(s.K.nonZeros()), name.c_str(), r.analyze_s, r.factor_s,
                  r.solve_s, r.residual, r.factor_entries, extra_kb / 1024.0,
                  r.ok ? "" : "FAILED ", r.note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
