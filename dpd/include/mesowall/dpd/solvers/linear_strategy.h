#pragma once
/// @file linear_strategy.h
/// @brief The linear solve of a Newton iteration: the direction dx of (K + mu I + K_c) dx = r over
/// the free DOFs, given the assembled sparse tangent. Newton chooses the shift mu; a strategy only
/// solves, or says that it could not (singular, or not positive definite where that is required).

#include <mesowall/dpd/scene_config.h>

#include <Eigen/SparseCore>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// One linear system of a Newton iteration, over the free DOFs.
struct LinearSystem {
  /// The assembled tangent plus the current shift, K + mu I (compressed).
  const Eigen::SparseMatrix<double>* matrix = nullptr;
  /// The right-hand side: the free forces (minus the residual).
  const Eigen::VectorXd* rhs = nullptr;
  /// The whole tangent applied to a vector, out = (K + mu I + K_c) v. K_c is the matrix-free part
  /// (the derivative of the terms' state-dependent coefficients) when `coupled`, else zero.
  std::function<void(const Eigen::VectorXd& v, Eigen::VectorXd& out)> apply_tangent;
  /// True when the matrix is not the whole tangent (K_c takes part): a direct solve of the matrix
  /// is then only an approximation, to be refined iteratively on apply_tangent.
  bool coupled = false;
  /// False when a follower load's full (non-symmetric) stiffness is in the matrix.
  bool symmetric = true;
  /// True for the exact Newton step: any non-singular tangent is accepted (its direction may lead
  /// to a saddle of the energy). False: the tangent must be positive definite and dx a descent
  /// direction, dx . rhs > 0.
  bool allow_indefinite = false;
  /// Largest |K_kk|: the scale of the singularity tests.
  double diag_scale = 1.0;
  /// Relative residual |rhs - K dx| / |rhs| asked of iterative solves (the inexact-Newton forcing
  /// term).
  double tolerance = 1e-4;
  /// The free DOFs (global indices 3 i + c) the rows stand for: a strategy may reuse what it kept
  /// from an earlier system only for the same set.
  const std::vector<int>* dof_of_free = nullptr;
};

/// Work counters of the linear solves, summed into the solve report.
struct LinearStats {
  int n_factorizations = 0;
  int n_iterations = 0; ///< Krylov iterations
};

/// Solves the linear systems of Newton's iterations. Implementations may keep factorizations
/// between calls (across iterations and load steps): a NewtonSolver keeps its strategy.
class LinearStrategy {
 public:
  virtual ~LinearStrategy() = default;
  /// Short identifier for logs ("direct", ...).
  virtual std::string name() const = 0;
  /// Sets dx to the direction of `system` and returns true, or returns false when the system's
  /// requirements cannot be met (singular; not positive definite or no descent direction when
  /// allow_indefinite is false; non-finite). Newton then raises the shift and asks again.
  virtual bool solve(const LinearSystem& system, Eigen::VectorXd& dx, LinearStats& stats) = 0;
};

/// The default strategy. Symmetric tangents: Eigen's SimplicialLDLT (the indefinite case is
/// accepted when |D| > 1e-14 diag_scale, the definite one when D > 0), refined by GMRES on the
/// whole tangent (the factorization as preconditioner) when coupled. Non-symmetric tangents:
/// GMRES preconditioned by the last factorization of kind `kind` (solvers/sparse_direct.h:
/// UMFPACK with METIS nested dissection by default, Eigen's SparseLU, or CHOLMOD on the symmetric
/// part), kept across calls and refreshed when GMRES needs many iterations. An inexact kind
/// (cholmod) is first refactorized and retried with GMRES; if that fails too, a fresh exact LU of
/// the current matrix (UMFPACK for cholmod), whose solve (GMRES-refined when coupled) is the step.
std::unique_ptr<LinearStrategy>
make_direct_linear_strategy(SolverConfig::LinearSolver kind = SolverConfig::LinearSolver::umfpack);

} // namespace mesowall::dpd
