/// @file study_newton_linear.cc
/// @brief Linear solvers for Newton's tangent on the table-1 tube at refinement 0..L: each
/// candidate factors (or iterates on) the same matrix, and the program prints the analysis,
/// factorization and solve times, the relative residual of the solve, the factor's stored
/// entries and the peak memory the candidate added (VmHWM of a forked child), one row per
/// (level, candidate). The matrix is the symmetric tangent of the free DOFs (every term's
/// add_hessian, the luminal pressure's symmetric part; $STUDY_TANGENT=full: Newton's
/// non-symmetric one) at a loaded state: the reference tube stretched homogeneously
/// (lambda_theta, lambda_z; $STUDY_STRETCH) under 20 kPa. Candidates amg_gmres / amg_cg: Trilinos
/// ML smoothed-aggregation AMG through deal.II's TrilinosWrappers with GMRES / CG. Not a test: a
/// measurement (docs/dpd-quasi-static.md "Linear solver at scale").
///
/// Usage: study_newton_linear [max_level=4] [candidates=all (comma-separated names)] [min_level=0]
///        study_newton_linear sweep LEVEL [cholmod|umfpack|eigen_lu|amg]   (the case's whole
///            sweep; amg: GMRES + ML AMG with the UMFPACK LU as fallback, plugged into Newton
///            through RunOptions::linear_strategy; $STUDY_DUMP=prefix writes Newton's systems)
///        study_newton_linear scene LEVEL   (memory of the scene alone, per particle)
///        study_newton_linear files CANDIDATES BASE...   (candidates on systems of $STUDY_DUMP)
/// The case file: $STUDY_CASE, default cases/tube_a30_neo_hookean.prm (run from the source root).

#include <mesowall/compare/case.h>
#include <mesowall/compare/case_parser.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/gmres.h>
#include <mesowall/dpd/solvers/linear_strategy.h>
#include <mesowall/dpd/solvers/sparse_direct.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <unsupported/Eigen/IterativeSolvers>
#include <unsupported/Eigen/SparseExtra>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>
#include <Epetra_MpiComm.h>
#include <Epetra_Vector.h>
#include <Teuchos_ParameterList.hpp>
#include <ml_MultiLevelPreconditioner.h>
#include <mpi.h>
#include <petscksp.h>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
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
  std::vector<int> dof_of_free; ///< global DOF 3 i + c of each row
  Positions x;                  ///< the loaded positions (rotation modes of the AMG)
};

/// The tangent the study assembles ($STUDY_TANGENT): "symmetric" (default: every term's Hessian,
/// the pressure's symmetric part) or "full" (Newton's: the follower pressure's non-symmetric
/// stiffness); $STUDY_SHIFT: Newton's Levenberg-Marquardt shift mu / max |K_kk| added (default 0).
std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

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
  if (env_or("STUDY_TANGENT", "symmetric") == "full") {
    scene.hessian(x, true, t);
  } else {
    for (const auto& term : scene.terms)
      if (term->has_hessian())
        term->add_hessian(x, t);
  }
  for (const auto& e : t) {
    const int i = free_index[e.row()], j = free_index[e.col()];
    if (i >= 0 && j >= 0)
      r.emplace_back(i, j, e.value());
  }
  System s;
  s.K.resize(n_free, n_free);
  s.K.setFromTriplets(r.begin(), r.end());
  if (const double mu = std::stod(env_or("STUDY_SHIFT", "0")); mu > 0.0) {
    const double d = s.K.diagonal().cwiseAbs().maxCoeff();
    SpMat shift(n_free, n_free);
    shift.setIdentity();
    s.K += (mu * d) * shift;
  }
  s.K.makeCompressed();
  for (int k = 0; k < n_dof; ++k)
    if (free_index[k] >= 0)
      s.dof_of_free.push_back(k);
  s.x = x;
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
template <class S>
double cholmod_entries(const S& s) {
  // const_cast: Eigen exposes the factor only through the non-const cholmod() common object.
  auto& c = const_cast<S&>(s).cholmod();
  return c.lnz;
}

/// Trilinos ML smoothed-aggregation AMG (through deal.II's TrilinosWrappers) as the
/// preconditioner of GMRES (right preconditioned, restart 50) or CG, on MPI_COMM_SELF. The
/// matrix handed to ML holds every DOF of the scene, 3 per particle (ML's "PDE equations" = 3
/// needs whole node blocks): the fixed DOFs are identity rows scaled by the largest diagonal
/// entry. The near-null space is the three translations, with $AMG_ROTATIONS=1 also the three
/// rotations about the centroid. Options (environment): AMG_SMOOTHER (Chebyshev | "symmetric
/// Gauss-Seidel" | ILU | ...), AMG_SWEEPS (2), AMG_THRESHOLD (aggregation threshold, 1e-4),
/// AMG_CYCLES (1), AMG_WCYCLE (0), AMG_ELLIPTIC (1), AMG_MAXIT (2000). Iterations and CPU time to
/// relative residuals 1e-4 (Newton's forcing term) and 1e-8, each from a zero guess: note "it4 N t4
/// S it8 M"; solve_s is the 1e-8 solve, factor_s the AMG setup, entries|it the 1e-8 iterations.
void ensure_mpi() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  }
}

Result amg(const System& s, bool cg) {
  namespace TW = dealii::TrilinosWrappers;
  ensure_mpi();
  Result r;
  const int n_free = static_cast<int>(s.K.rows());
  const int n = static_cast<int>(3 * s.n_particles);
  const double d = s.K.diagonal().cwiseAbs().maxCoeff();
  // The whole-DOF matrix, row major.
  std::vector<char> is_free(static_cast<std::size_t>(n), 0);
  for (int k : s.dof_of_free)
    is_free[static_cast<std::size_t>(k)] = 1;
  // The whole-DOF matrix (row major) and, with $AMG_PREC_SHIFT = sigma >= 0, the matrix the
  // hierarchy is built from: the symmetric part + sigma d I (d the largest |diagonal entry|).
  const double sigma = std::stod(env_or("AMG_PREC_SHIFT", "-1"));
  auto whole = [&](bool shifted) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(2 * static_cast<std::size_t>(s.K.nonZeros()) + 2 * static_cast<std::size_t>(n));
    const double f = shifted ? 0.5 : 1.0;
    for (int c = 0; c < s.K.outerSize(); ++c)
      for (SpMat::InnerIterator it(s.K, c); it; ++it) {
        const int i = s.dof_of_free[static_cast<std::size_t>(it.row())];
        const int j = s.dof_of_free[static_cast<std::size_t>(it.col())];
        t.emplace_back(i, j, f * it.value());
        if (shifted)
          t.emplace_back(j, i, f * it.value());
      }
    for (int k = 0; k < n; ++k)
      t.emplace_back(k, k, is_free[static_cast<std::size_t>(k)] ? (shifted ? sigma * d : 0.0) : d);
    Eigen::SparseMatrix<double, Eigen::RowMajor> a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    a.makeCompressed();
    return a;
  };
  auto t0 = Clock::now();
  Epetra_MpiComm comm(MPI_COMM_SELF);
  Epetra_Map map(n, 0, comm);
  auto to_trilinos = [&](const Eigen::SparseMatrix<double, Eigen::RowMajor>& a,
                         TW::SparseMatrix& m) {
    std::vector<int> row_nnz(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      row_nnz[static_cast<std::size_t>(i)] = a.outerIndexPtr()[i + 1] - a.outerIndexPtr()[i];
    Epetra_CrsMatrix e(Copy, map, row_nnz.data(), true);
    for (int i = 0; i < n; ++i)
      e.InsertGlobalValues(i, row_nnz[static_cast<std::size_t>(i)],
                           a.valuePtr() + a.outerIndexPtr()[i],
                           a.innerIndexPtr() + a.outerIndexPtr()[i]);
    e.FillComplete();
    m.reinit(e, true);
  };
  TW::SparseMatrix matrix, shifted_matrix;
  to_trilinos(whole(false), matrix);
  if (sigma >= 0.0)
    to_trilinos(whole(true), shifted_matrix);
  const TW::SparseMatrix& hierarchy_matrix = sigma >= 0.0 ? shifted_matrix : matrix;
  const double convert_s = seconds_since(t0);
  TW::PreconditionAMG::AdditionalData data;
  data.elliptic = std::stoi(env_or("AMG_ELLIPTIC", "1")) != 0;
  data.higher_order_elements = false;
  data.n_cycles = static_cast<unsigned>(std::stoi(env_or("AMG_CYCLES", "1")));
  data.w_cycle = std::stoi(env_or("AMG_WCYCLE", "0")) != 0;
  data.aggregation_threshold = std::stod(env_or("AMG_THRESHOLD", "1e-4"));
  data.smoother_sweeps = static_cast<unsigned>(std::stoi(env_or("AMG_SWEEPS", "2")));
  const std::string smoother = env_or("AMG_SMOOTHER", "Chebyshev");
  data.smoother_type = smoother.c_str();
  data.constant_modes.assign(3, std::vector<bool>(static_cast<std::size_t>(n), false));
  for (int k = 0; k < n; ++k)
    data.constant_modes[static_cast<std::size_t>(k % 3)][static_cast<std::size_t>(k)] = true;
  const bool rotations = std::stoi(env_or("AMG_ROTATIONS", "0")) != 0;
  TW::PreconditionAMG amg;
  t0 = Clock::now();
  Teuchos::ParameterList params;
  std::unique_ptr<Epetra_MultiVector> modes;
  data.set_parameters(params, modes, hierarchy_matrix);
  std::vector<double> null_space;
  if (rotations) {
    const Eigen::Vector3d c = s.x.rowwise().mean();
    null_space.assign(static_cast<std::size_t>(6 * n), 0.0);
    for (int i = 0; i < static_cast<int>(s.n_particles); ++i) {
      const Eigen::Vector3d p = s.x.col(i) - c;
      for (int m = 0; m < 3; ++m)
        null_space[static_cast<std::size_t>(m * n + 3 * i + m)] = 1.0;
      // rotations about z, x, y: (-y, x, 0), (0, -z, y), (z, 0, -x)
      double* rz = &null_space[static_cast<std::size_t>(3 * n + 3 * i)];
      double* rx = &null_space[static_cast<std::size_t>(4 * n + 3 * i)];
      double* ry = &null_space[static_cast<std::size_t>(5 * n + 3 * i)];
      rz[0] = -p.y(), rz[1] = p.x();
      rx[1] = -p.z(), rx[2] = p.y();
      ry[0] = p.z(), ry[2] = -p.x();
    }
    params.set("null space: type", "pre-computed");
    params.set("null space: dimension", 6);
    params.set("null space: vectors", null_space.data());
  }
  amg.initialize(hierarchy_matrix, params);
  r.factor_s = seconds_since(t0);
  r.analyze_s = convert_s;
  const dealii::IndexSet all = dealii::complete_index_set(static_cast<unsigned>(n));
  TW::MPI::Vector rhs(all, MPI_COMM_SELF), x(all, MPI_COMM_SELF);
  for (int k = 0; k < n_free; ++k)
    rhs[static_cast<unsigned>(s.dof_of_free[static_cast<std::size_t>(k)])] = s.b[k];
  rhs.compress(dealii::VectorOperation::insert);
  const double bn = rhs.l2_norm();
  int iterations[2] = {-1, -1};
  double times[2] = {NAN, NAN};
  const double tolerances[2] = {1e-4, 1e-8};
  const unsigned max_iterations = static_cast<unsigned>(std::stoi(env_or("AMG_MAXIT", "2000")));
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1 && iterations[0] < 0)
      break; // 1e-4 not reached: 1e-8 neither
    x = 0.0;
    dealii::SolverControl control(max_iterations, tolerances[pass] * bn, false, false);
    t0 = Clock::now();
    try {
      if (cg) {
        dealii::SolverCG<TW::MPI::Vector> solver(control);
        solver.solve(matrix, x, rhs, amg);
      } else {
        dealii::SolverGMRES<TW::MPI::Vector> solver(
            control, dealii::SolverGMRES<TW::MPI::Vector>::AdditionalData(52, true));
        solver.solve(matrix, x, rhs, amg);
      }
      iterations[pass] = static_cast<int>(control.last_step());
    } catch (const std::exception&) {
      iterations[pass] = -static_cast<int>(control.last_step());
    }
    times[pass] = seconds_since(t0);
  }
  TW::MPI::Vector res(all, MPI_COMM_SELF);
  matrix.vmult(res, x);
  res -= rhs;
  r.residual = res.l2_norm() / bn;
  r.solve_s = times[1];
  r.factor_entries = iterations[1];
  r.ok = iterations[0] >= 0 && iterations[1] >= 0 && r.residual < 1e-6;
  std::ostringstream note;
  note << "it4 " << iterations[0] << " t4 " << times[0] << " it8 " << iterations[1];
  r.note = note.str();
  return r;
}

/// hypre BoomerAMG (classical Ruge-Stueben AMG) through PETSc's PCHYPRE, as the right
/// preconditioner of PETSc's GMRES(50), on the same whole-DOF matrix as amg() (fixed DOFs as
/// scaled identity rows, block size 3). PETSc options from $BAMG_OPTS (e.g.
/// "-pc_hypre_boomeramg_strong_threshold 0.5 -pc_hypre_boomeramg_nodal_coarsening 6"). Reported
/// like amg(): setup (KSPSetUp) as factor_s, "it4 N t4 S it8 M" in the note.
Result boomeramg(const System& s) {
  ensure_mpi();
  PetscInitializeNoArguments();
  Result r;
  const int n_free = static_cast<int>(s.K.rows());
  const int n = static_cast<int>(3 * s.n_particles);
  const double d = s.K.diagonal().cwiseAbs().maxCoeff();
  std::vector<char> is_free(static_cast<std::size_t>(n), 0);
  for (int k : s.dof_of_free)
    is_free[static_cast<std::size_t>(k)] = 1;
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < s.K.outerSize(); ++c)
    for (SpMat::InnerIterator it(s.K, c); it; ++it)
      t.emplace_back(s.dof_of_free[static_cast<std::size_t>(it.row())],
                     s.dof_of_free[static_cast<std::size_t>(it.col())], it.value());
  for (int k = 0; k < n; ++k)
    if (!is_free[static_cast<std::size_t>(k)])
      t.emplace_back(k, k, d);
  Eigen::SparseMatrix<double, Eigen::RowMajor> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  std::vector<PetscInt> nnz(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    nnz[static_cast<std::size_t>(i)] = a.outerIndexPtr()[i + 1] - a.outerIndexPtr()[i];
  Mat A;
  MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 0, nnz.data(), &A);
  MatSetBlockSize(A, 3);
  for (int i = 0; i < n; ++i) {
    std::vector<PetscInt> cols(a.innerIndexPtr() + a.outerIndexPtr()[i],
                               a.innerIndexPtr() + a.outerIndexPtr()[i + 1]);
    MatSetValues(A, 1, &i, static_cast<PetscInt>(cols.size()), cols.data(),
                 a.valuePtr() + a.outerIndexPtr()[i], INSERT_VALUES);
  }
  MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
  Vec b, x;
  MatCreateVecs(A, &x, &b);
  VecSet(b, 0.0);
  for (int k = 0; k < n_free; ++k)
    VecSetValue(b, s.dof_of_free[static_cast<std::size_t>(k)], s.b[k], INSERT_VALUES);
  VecAssemblyBegin(b);
  VecAssemblyEnd(b);
  PetscOptionsInsertString(nullptr, env_or("BAMG_OPTS", "").c_str());
  KSP ksp;
  KSPCreate(PETSC_COMM_SELF, &ksp);
  KSPSetOperators(ksp, A, A);
  KSPSetType(ksp, KSPGMRES);
  KSPGMRESSetRestart(ksp, 50);
  KSPSetPCSide(ksp, PC_RIGHT);
  KSPSetInitialGuessNonzero(ksp, PETSC_FALSE);
  PC pc;
  KSPGetPC(ksp, &pc);
  PCSetType(pc, PCHYPRE);
  PCHYPRESetType(pc, "boomeramg");
  KSPSetFromOptions(ksp);
  auto t0 = Clock::now();
  const PetscErrorCode setup = KSPSetUp(ksp);
  PCSetUp(pc);
  r.factor_s = seconds_since(t0);
  r.analyze_s = 0.0;
  int iterations[2] = {-1, -1};
  double times[2] = {NAN, NAN};
  const double tolerances[2] = {1e-4, 1e-8};
  const int max_iterations = std::stoi(env_or("AMG_MAXIT", "2000"));
  for (int pass = 0; pass < 2 && setup == 0; ++pass) {
    if (pass == 1 && iterations[0] < 0)
      break;
    KSPSetTolerances(ksp, tolerances[pass], 1e-300, 1e10, max_iterations);
    t0 = Clock::now();
    KSPSolve(ksp, b, x);
    times[pass] = seconds_since(t0);
    PetscInt it = 0;
    KSPGetIterationNumber(ksp, &it);
    KSPConvergedReason reason;
    KSPGetConvergedReason(ksp, &reason);
    iterations[pass] = reason > 0 ? static_cast<int>(it) : -static_cast<int>(it);
  }
  Vec res;
  VecDuplicate(b, &res);
  MatMult(A, x, res);
  VecAXPY(res, -1.0, b);
  PetscReal rn = 0.0, bn = 0.0;
  VecNorm(res, NORM_2, &rn);
  VecNorm(b, NORM_2, &bn);
  r.residual = rn / bn;
  r.solve_s = times[1];
  r.factor_entries = iterations[1];
  r.ok = iterations[0] >= 0 && iterations[1] >= 0 && r.residual < 1e-6;
  std::ostringstream note;
  note << "it4 " << iterations[0] << " t4 " << times[0] << " it8 " << iterations[1];
  r.note = note.str();
  KSPDestroy(&ksp);
  VecDestroy(&res);
  VecDestroy(&x);
  VecDestroy(&b);
  MatDestroy(&A);
  return r;
}

/// ---- The AMG linear strategy of `sweep LEVEL amg` (Trilinos ML directly, on Epetra) ----

/// One V-cycle of smoothed-aggregation AMG (ML: Chebyshev smoother of degree 2, aggregation
/// threshold 1e-5, KLU on the coarsest level of <= 2000 rows, the three translations as the
/// near-null space, three DOFs per node) on the matrix of the free DOFs. ML sees every DOF of the
/// scene (3 per particle, for whole node blocks): the fixed ones are identity rows scaled by the
/// largest diagonal entry, decoupled from the rest. A preconditioner only (exact() false). MPI is
/// initialized on first use when the program has not.
class AlgebraicMultigrid {
 public:
  AlgebraicMultigrid();
  ~AlgebraicMultigrid();
  AlgebraicMultigrid(const AlgebraicMultigrid&) = delete;
  AlgebraicMultigrid& operator=(const AlgebraicMultigrid&) = delete;

  /// The global DOF (3 i + c) of each row of the matrices to come; before analyze(). Without it
  /// the rows are taken as whole node blocks 0, 1, 2 | 3, 4, 5 | ...
  void set_dofs(const std::vector<int>& dof_of_free);
  /// Records the size (the hierarchy depends on the values: it is built by factorize()).
  using Matrix = SpMat;
  void analyze(const Matrix& a);
  /// Builds the hierarchy for a; false if ML failed or a is not finite.
  bool factorize(const Matrix& a);
  /// One V-cycle applied to b (NaN before a successful factorize()).
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Rows of all the levels' operators' entries (the operator complexity times nnz(a)).
  double factor_entries() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct AlgebraicMultigrid::Impl {
  std::vector<int> dof_of_free;
  int n_free = 0, n = 0; // rows of the free matrix, of ML's matrix
  std::unique_ptr<Epetra_MpiComm> comm;
  std::unique_ptr<Epetra_Map> map;
  std::unique_ptr<Epetra_CrsMatrix> matrix;
  std::unique_ptr<ML_Epetra::MultiLevelPreconditioner> ml;
  std::vector<double> null_space; // the translations, n x 3, column major
  mutable std::vector<double> in, out;
  double entries = 0.0;

  int global(int k) const {
    return dof_of_free.empty() ? k : dof_of_free[static_cast<std::size_t>(k)];
  }
  void clear() {
    ml.reset();
    matrix.reset();
    entries = 0.0;
  }
};

AlgebraicMultigrid::AlgebraicMultigrid()
    : impl_(std::make_unique<Impl>()) {}

AlgebraicMultigrid::~AlgebraicMultigrid() {
  impl_->clear();
}

void AlgebraicMultigrid::set_dofs(const std::vector<int>& dof_of_free) {
  impl_->dof_of_free = dof_of_free;
}

void AlgebraicMultigrid::analyze(const Matrix& a) {
  Impl& m = *impl_;
  m.clear();
  m.n_free = static_cast<int>(a.rows());
  if (!m.dof_of_free.empty() && static_cast<int>(m.dof_of_free.size()) != m.n_free)
    m.dof_of_free.clear();
  int last = m.n_free - 1;
  for (int k = 0; k < m.n_free; ++k)
    last = std::max(last, m.global(k));
  m.n = 3 * (last / 3 + 1);
  ensure_mpi();
  m.comm = std::make_unique<Epetra_MpiComm>(MPI_COMM_SELF);
  m.map = std::make_unique<Epetra_Map>(m.n, 0, *m.comm);
  m.null_space.assign(static_cast<std::size_t>(3 * m.n), 0.0);
  for (int k = 0; k < m.n; ++k)
    m.null_space[static_cast<std::size_t>((k % 3) * m.n + k)] = 1.0;
  m.in.assign(static_cast<std::size_t>(m.n), 0.0);
  m.out.assign(static_cast<std::size_t>(m.n), 0.0);
}

bool AlgebraicMultigrid::factorize(const Matrix& a) {
  Impl& m = *impl_;
  m.clear();
  if (!m.map || a.rows() != m.n_free || a.cols() != m.n_free)
    return false;
  double d = 0.0;
  for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    for (Matrix::InnerIterator it(a, c); it; ++it) {
      if (!std::isfinite(it.value()))
        return false;
      if (it.row() == it.col())
        d = std::max(d, std::abs(it.value()));
    }
  if (!(d > 0.0))
    return false;
  // The whole-DOF matrix by rows (a is by columns): counts, then entries.
  std::vector<char> is_free(static_cast<std::size_t>(m.n), 0);
  for (int k = 0; k < m.n_free; ++k)
    is_free[static_cast<std::size_t>(m.global(k))] = 1;
  std::vector<int> start(static_cast<std::size_t>(m.n) + 1, 0);
  for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    for (Matrix::InnerIterator it(a, c); it; ++it)
      ++start[static_cast<std::size_t>(m.global(static_cast<int>(it.row()))) + 1];
  for (int k = 0; k < m.n; ++k)
    if (!is_free[static_cast<std::size_t>(k)])
      ++start[static_cast<std::size_t>(k) + 1];
  for (int k = 0; k < m.n; ++k)
    start[static_cast<std::size_t>(k) + 1] += start[static_cast<std::size_t>(k)];
  std::vector<int> fill(start.begin(), start.end() - 1),
      cols(static_cast<std::size_t>(start.back()));
  std::vector<double> values(cols.size());
  for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    for (Matrix::InnerIterator it(a, c); it; ++it) {
      const int r = m.global(static_cast<int>(it.row()));
      const int p = fill[static_cast<std::size_t>(r)]++;
      cols[static_cast<std::size_t>(p)] = m.global(static_cast<int>(c));
      values[static_cast<std::size_t>(p)] = it.value();
    }
  for (int k = 0; k < m.n; ++k)
    if (!is_free[static_cast<std::size_t>(k)]) {
      const int p = fill[static_cast<std::size_t>(k)]++;
      cols[static_cast<std::size_t>(p)] = k;
      values[static_cast<std::size_t>(p)] = d;
    }
  std::vector<int> row_nnz(static_cast<std::size_t>(m.n));
  for (int k = 0; k < m.n; ++k)
    row_nnz[static_cast<std::size_t>(k)] =
        start[static_cast<std::size_t>(k) + 1] - start[static_cast<std::size_t>(k)];
  try {
    m.matrix = std::make_unique<Epetra_CrsMatrix>(Copy, *m.map, row_nnz.data(), true);
    for (int k = 0; k < m.n; ++k)
      if (m.matrix->InsertGlobalValues(k, row_nnz[static_cast<std::size_t>(k)],
                                       values.data() + start[static_cast<std::size_t>(k)],
                                       cols.data() + start[static_cast<std::size_t>(k)]) < 0)
        return false;
    if (m.matrix->FillComplete() != 0)
      return false;
    // deal.II's TrilinosWrappers::PreconditionAMG settings for an elliptic problem, with the
    // aggregation threshold 1e-5 (1e-4: 10 % fewer GMRES iterations, but a setup and a V-cycle
    // twice as expensive; bench/study_newton_linear).
    Teuchos::ParameterList p;
    ML_Epetra::SetDefaults("SA", p);
    p.set("smoother: type", "Chebyshev");
    p.set("coarse: type", "Amesos-KLU");
    p.set("initialize random seed", true); // deterministic eigenvalue estimates
    p.set("smoother: sweeps", 2);
    p.set("cycle applications", 1);
    p.set("prec type", "MGV");
    p.set("smoother: Chebyshev alpha", 10.0);
    p.set("smoother: ifpack overlap", 0);
    p.set("aggregation: threshold", 1e-5);
    p.set("coarse: max size", 2000);
    p.set("ML output", 0);
    p.set("PDE equations", 3);
    p.set("null space: type", "pre-computed");
    p.set("null space: dimension", 3);
    p.set("null space: vectors", m.null_space.data());
    m.ml = std::make_unique<ML_Epetra::MultiLevelPreconditioner>(*m.matrix, p, true);
  } catch (const std::exception&) {
    m.clear();
    return false;
  } catch (int) { // Epetra and ML throw error codes
    m.clear();
    return false;
  }
  const ML* ml = m.ml->GetML();
  m.entries = 0.0;
  if (ml) // levels 0 (finest) .. ML_num_actual_levels - 1 (ML's "increasing" ordering)
    for (int l = 0; l < std::min(ml->ML_num_actual_levels, ml->ML_num_levels); ++l)
      m.entries += std::max(0, ml->Amat[l].N_nonzeros);
  if (!(m.entries > 0.0))
    m.entries = static_cast<double>(m.matrix->NumGlobalNonzeros());
  return true;
}

Eigen::VectorXd AlgebraicMultigrid::solve(const Eigen::VectorXd& b) const {
  const Impl& m = *impl_;
  Eigen::VectorXd x(b.size());
  if (!m.ml || b.size() != m.n_free) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  std::fill(m.in.begin(), m.in.end(), 0.0);
  for (int k = 0; k < m.n_free; ++k)
    m.in[static_cast<std::size_t>(m.global(k))] = b[k];
  Epetra_Vector in(View, *m.map, m.in.data()), out(View, *m.map, m.out.data());
  if (m.ml->ApplyInverse(in, out) != 0) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  for (int k = 0; k < m.n_free; ++k)
    x[k] = m.out[static_cast<std::size_t>(m.global(k))];
  return x;
}

double AlgebraicMultigrid::factor_entries() const {
  return impl_->entries;
}

/// The AMG strategy of `sweep LEVEL amg`, handed to Newton through RunOptions::linear_strategy:
/// GMRES(40) on the whole tangent (symmetric or not) preconditioned by one AMG V-cycle per
/// iteration. The hierarchy is kept across calls (iterations and load steps) while GMRES gains
/// digits of the residual at least 2/3 as fast per iteration as right after the setup, else
/// rebuilt; where GMRES fails with a fresh hierarchy (200 iterations), a fresh UMFPACK LU of the
/// current matrix, whose solve (GMRES-refined when coupled) is the step. Counts its setups,
/// GMRES iterations and fallbacks.
class AmgLinearStrategy : public LinearStrategy {
 public:
  int setups = 0, gmres_iterations = 0, fallbacks = 0, solves = 0;
  double setup_s = 0.0, gmres_s = 0.0, lu_s = 0.0;

  std::string name() const override { return "amg"; }
  bool solve(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) override {
    ++solves;
    if (valid_ && !stale_ && dofs_ == *s.dof_of_free && iterate(s, false, dx, stats))
      return true;
    if (setup(s, stats) && iterate(s, true, dx, stats))
      return true;
    ++fallbacks;
    const auto t0 = Clock::now();
    SparseDirectLU lu(SolverConfig::LinearSolver::umfpack);
    ++stats.n_factorizations;
    lu.analyze(*s.matrix);
    const bool ok = lu.factorize(*s.matrix);
    if (ok) {
      dx = lu.solve(*s.rhs);
      if (s.coupled) {
        Eigen::VectorXd d;
        int n_it = 0;
        if (gmres(s.apply_tangent, lu, *s.rhs, d, s.tolerance, 30, 30, &n_it))
          dx = d;
        stats.n_iterations += n_it;
      }
    }
    lu_s += seconds_since(t0);
    return ok && usable(s, dx);
  }

 private:
  static constexpr int max_iterations = 200, restart = 40;

  static bool usable(const LinearSystem& s, const Eigen::VectorXd& dx) {
    return dx.allFinite() && (s.allow_indefinite || dx.dot(*s.rhs) > 0.0);
  }

  bool setup(const LinearSystem& s, LinearStats& stats) {
    const auto t0 = Clock::now();
    if (dofs_ != *s.dof_of_free || rows_ != s.matrix->rows()) {
      dofs_ = *s.dof_of_free;
      rows_ = s.matrix->rows();
      amg_.set_dofs(dofs_);
      amg_.analyze(*s.matrix);
    }
    valid_ = amg_.factorize(*s.matrix);
    ++stats.n_factorizations;
    ++setups;
    stale_ = false;
    setup_s += seconds_since(t0);
    return valid_;
  }

  /// GMRES with the kept hierarchy; a kept (not fresh) one is given 1.5 times the iterations the
  /// fresh one's rate asks for this tolerance.
  bool iterate(const LinearSystem& s, bool fresh, Eigen::VectorXd& dx, LinearStats& stats) {
    const auto t0 = Clock::now();
    const double digits = -std::log10(std::max(s.tolerance, 1e-16));
    int max_it = max_iterations;
    if (!fresh && fresh_rate_ > 0.0)
      max_it = std::clamp(static_cast<int>(1.5 * digits / fresh_rate_) + 1, 20, max_iterations);
    int n_it = 0;
    const bool ok = gmres(s.apply_tangent, amg_, *s.rhs, dx, s.tolerance, max_it, restart, &n_it) &&
                    usable(s, dx);
    stats.n_iterations += n_it;
    gmres_iterations += n_it;
    const double rate = digits / std::max(n_it, 1);
    if (fresh)
      fresh_rate_ = ok ? rate : 0.0;
    else if (!ok || rate < (2.0 / 3.0) * fresh_rate_)
      stale_ = true;
    gmres_s += seconds_since(t0);
    return ok;
  }

  AlgebraicMultigrid amg_;
  std::vector<int> dofs_;
  Eigen::Index rows_ = -1;
  bool valid_ = false;      // amg_ holds a hierarchy for the DOFs dofs_
  bool stale_ = false;      // GMRES slowed down with it: rebuild at the next use
  double fresh_rate_ = 0.0; // digits of residual per GMRES iteration right after the setup
};

/// Writes the systems Newton hands to another strategy ($STUDY_DUMP=prefix: every
/// $STUDY_DUMP_EVERY-th (default 1) as prefixN_K.mtx, prefixN_b.mtx, prefixN_dofs.txt, the input
/// of `files`), then lets that strategy solve them.
class DumpingStrategy : public LinearStrategy {
 public:
  DumpingStrategy(std::shared_ptr<LinearStrategy> inner, std::string prefix, int every)
      : inner_(std::move(inner))
      , prefix_(std::move(prefix))
      , every_(std::max(every, 1)) {}
  std::string name() const override { return inner_->name(); }
  bool solve(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) override {
    if (count_++ % every_ == 0) {
      const std::string base = prefix_ + std::to_string(count_ - 1);
      Eigen::saveMarket(*s.matrix, base + "_K.mtx");
      Eigen::saveMarketVector(*s.rhs, base + "_b.mtx");
      std::ofstream f(base + "_dofs.txt");
      for (int k : *s.dof_of_free)
        f << k << '\n';
    }
    return inner_->solve(s, dx, stats);
  }

 private:
  std::shared_ptr<LinearStrategy> inner_;
  std::string prefix_;
  int every_;
  int count_ = 0;
};

Result run_candidate(const std::string& name, const System& sys) {
  const SpMat& K = sys.K;
  const Eigen::VectorXd& b = sys.b;
  if (name == "amg_gmres" || name == "amg_cg")
    return amg(sys, name == "amg_cg");
  if (name == "boomeramg_gmres")
    return boomeramg(sys);
  if (name == "strategy_amg" || name == "strategy_umfpack") {
    // The Newton path's own strategy on this system: setup + GMRES to 1e-4, then 1e-8.
    std::unique_ptr<LinearStrategy> strategy;
    if (name == "strategy_amg")
      strategy = std::make_unique<AmgLinearStrategy>();
    else
      strategy = make_direct_linear_strategy(SolverConfig::LinearSolver::umfpack);
    LinearSystem ls;
    ls.matrix = &K;
    ls.rhs = &b;
    ls.apply_tangent = [&K](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = K * v; };
    ls.symmetric = false;
    ls.allow_indefinite = true;
    ls.diag_scale = K.diagonal().cwiseAbs().maxCoeff();
    ls.dof_of_free = &sys.dof_of_free;
    Result r;
    Eigen::VectorXd x;
    std::ostringstream note;
    for (double tol : {1e-4, 1e-8}) {
      ls.tolerance = tol;
      LinearStats stats;
      const auto t0 = Clock::now();
      const bool ok = strategy->solve(ls, x, stats);
      const double t = seconds_since(t0);
      r.residual = (K * x - b).norm() / b.norm();
      r.ok = ok;
      r.solve_s = t;
      r.factor_entries = stats.n_iterations;
      note << "tol " << tol << " it " << stats.n_iterations << " fact " << stats.n_factorizations
           << " t " << t << " res " << r.residual << "; ";
    }
    r.note = note.str();
    return r;
  }
  if (name == "eigen_lu_colamd") {
    Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> s;
    return direct<decltype(s)>(
        K, b, s, [](const auto& f) { return static_cast<double>(f.nnzL() + f.nnzU()); });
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
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>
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
Result run_forked(const std::string& name, const System& sys, long* extra_kb) {
  int fd[2];
  if (pipe(fd) != 0)
    return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    if (name.rfind("amg", 0) == 0 || name == "strategy_amg" || name == "boomeramg_gmres")
      ensure_mpi(); // MPI's own ~40 MB are not the candidate's
    // The parent's free heap is resident (the candidate would reuse it unseen) and its peak
    // resident set is inherited: give the free pages back, then reset the peak to the current.
    malloc_trim(0);
    std::ofstream("/proc/self/clear_refs") << "5";
    const long rss0 = status_kb("VmRSS:");
    Result r = run_candidate(name, sys);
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
  // Numbers as words read by strtod (which takes "nan"; operator>> stops there).
  std::string w[7];
  for (auto& word : w)
    in >> word;
  double* fields[] = {&r.analyze_s, &r.factor_s, &r.solve_s, &r.residual, &r.factor_entries};
  for (int k = 0; k < 5; ++k)
    *fields[k] = std::strtod(w[k].c_str(), nullptr);
  r.ok = w[5] == "1";
  *extra_kb = std::strtol(w[6].c_str(), nullptr, 10);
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
  RunOptions options;
  std::shared_ptr<AmgLinearStrategy> amg;
  if (solver == "amg") {
    amg = std::make_shared<AmgLinearStrategy>();
    options.linear_strategy = amg;
  }
  if (const char* prefix = std::getenv("STUDY_DUMP")) {
    std::shared_ptr<LinearStrategy> inner = options.linear_strategy;
    if (!inner)
      inner = make_direct_linear_strategy(c.solver.linear_solver);
    options.linear_strategy = std::make_shared<DumpingStrategy>(
        inner, prefix, std::stoi(env_or("STUDY_DUMP_EVERY", "1")));
  }
  const DpdRun run = run_quasi_static(c, options);
  const double cpu = Clock::now() - cpu0;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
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
  if (amg)
    std::printf("amg: linear solves %d setups %d (%.3f s) gmres iterations %d (%.3f s) "
                "fallback LUs %d (%.3f s)\n",
                amg->solves, amg->setups, amg->setup_s, amg->gmres_iterations, amg->gmres_s,
                amg->fallbacks, amg->lu_s);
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

/// Candidates on the real Newton systems of a sweep, written by `sweep` with $STUDY_DUMP=prefix
/// (prefixN_K.mtx, prefixN_b.mtx, prefixN_dofs.txt), with $STUDY_SHIFT as in loaded_tangent().
int from_files(const std::vector<std::string>& bases, const std::vector<std::string>& names) {
  for (const auto& base : bases) {
    System s;
    Eigen::loadMarket(s.K, base + "_K.mtx");
    s.K.makeCompressed();
    Eigen::loadMarketVector(s.b, base + "_b.mtx");
    if (const double mu = std::stod(env_or("STUDY_SHIFT", "0")); mu > 0.0) { // as Newton's
      SpMat shift(s.K.rows(), s.K.cols());
      shift.setIdentity();
      s.K += (mu * s.K.diagonal().cwiseAbs().maxCoeff()) * shift;
      s.K.makeCompressed();
    }
    std::ifstream in(base + "_dofs.txt");
    for (int k; in >> k;)
      s.dof_of_free.push_back(k);
    s.n_particles = s.dof_of_free.empty() ? 0 : s.dof_of_free.back() / 3 + 1;
    s.x = Positions::Zero(3, s.n_particles);
    for (const auto& name : names) {
      long extra_kb = -1;
      const Result r = run_forked(name, s, &extra_kb);
      std::printf("%-24s %-8ld %-20s %9.4f %9.4f %9.2e %11.4g %s%s\n", base.c_str(),
                  static_cast<long>(s.K.rows()), name.c_str(), r.factor_s, r.solve_s, r.residual,
                  r.factor_entries, r.ok ? "" : "FAILED ", r.note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

int main(int argc, char** argv) {
  if (const char* f = std::getenv("STUDY_CASE"))
    case_file = f;
  if (argc > 3 && std::string(argv[1]) == "files") {
    std::vector<std::string> names, bases(argv + 3, argv + argc);
    std::istringstream in(argv[2]);
    for (std::string n; std::getline(in, n, ',');)
      names.push_back(n);
    return from_files(bases, names);
  }
  if (argc > 1 && std::string(argv[1]) == "scene")
    return scene_memory(argc > 2 ? std::stoi(argv[2]) : 0);
  if (argc > 1 && std::string(argv[1]) == "sweep")
    return sweep(argc > 2 ? std::stoi(argv[2]) : 0, argc > 3 ? argv[3] : "umfpack");
  const int max_level = argc > 1 ? std::stoi(argv[1]) : 4;
  std::vector<std::string> names = {"eigen_lu_colamd",   "eigen_ldlt_amd",   "umfpack_amd",
                                    "umfpack_metis",     "cholmod_ldlt_amd", "cholmod_ldlt_metis",
                                    "cholmod_llt_metis", "cg_ichol",         "gmres_ilut",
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
    // $STUDY_STRETCH = "lambda_theta,lambda_z" (default 1.1,1.0: the loaded state of the
    // factorization table; 1.96,0.313: the end of the case's sweep).
    double lt = 1.10, lz = 1.0;
    std::sscanf(env_or("STUDY_STRETCH", "1.1,1.0").c_str(), "%lf,%lf", &lt, &lz);
    const System s = loaded_tangent(level, lt, lz, 20.0);
    for (const auto& name : names) {
      // Skip what is known to be too slow at this size (measured at the smaller levels).
      long extra_kb = -1;
      const Result r = run_forked(name, s, &extra_kb);
      std::printf("%-5d %-8ld %-8ld %-10ld %-20s %9.4f %9.4f %9.4f %9.2e %11.4g %9.1f %s%s\n",
                  level, s.n_particles, static_cast<long>(s.K.rows()),
                  static_cast<long>(s.K.nonZeros()), name.c_str(), r.analyze_s, r.factor_s,
                  r.solve_s, r.residual, r.factor_entries, extra_kb / 1024.0, r.ok ? "" : "FAILED ",
                  r.note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
