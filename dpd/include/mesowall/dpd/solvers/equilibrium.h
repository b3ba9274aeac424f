#pragma once
/// @file equilibrium.h
/// @brief Quasi-static equilibrium solvers: Newton on the total energy (sparse tangent, a linear
/// strategy, Levenberg-Marquardt shift, backtracking line search) and FIRE (force only).

#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/constraints.h>
#include <mesowall/dpd/solvers/residual.h>

#include <limits>
#include <memory>
#include <string>

namespace mesowall::dpd {

class LinearStrategy;

/// Outcome of one equilibrium solve at fixed loads.
struct SolveReport {
  bool converged = false;
  int iterations = 0;                                           ///< Newton or FIRE iterations
  double residual = std::numeric_limits<double>::quiet_NaN();   ///< relative (residual.h)
  double max_force = std::numeric_limits<double>::quiet_NaN();  ///< mN
  double load_scale = std::numeric_limits<double>::quiet_NaN(); ///< mN
  double energy = std::numeric_limits<double>::quiet_NaN();     ///< mJ
  int n_factorizations = 0;                                     ///< Newton only
  int n_linear_iterations = 0; ///< Newton only: GMRES iterations (non-symmetric tangent)
  std::string failure; ///< why it did not converge (iteration, term, particle)

  /// Records the state after iteration `it`: its residual (relative, max free force, load scale)
  /// and energy.
  void record(int it, const Residual& r, double e) {
    iterations = it;
    residual = r.relative;
    max_force = r.max_free_force;
    load_scale = r.load_scale;
    energy = e;
  }
};

/// Options shared by the solvers.
struct EquilibriumOptions {
  double tolerance = 1e-8; ///< on the relative residual
  int max_iterations = 200;
  bool verbose = false;
  /// Newton: use the full non-symmetric tangent of the terms that have one (a follower load:
  /// ForceTerm::add_full_tangent, e.g. the luminal pressure) instead of the symmetric part their
  /// add_hessian() gives; the linear strategy then solves a non-symmetric system.
  bool full_load_tangents = true;
  /// Newton: take the exact (unshifted) Newton step first, even where the tangent is indefinite,
  /// judging it by the force residual; the Levenberg-Marquardt shift is used only when that step
  /// fails. This converges to equilibria that are saddle points of the energy (docs/
  /// dpd-quasi-static.md: the open alpha = 40/50 deg tubes, whose matrix is in axial compression).
  bool allow_saddle = true;
  /// Newton: stagnation shift. After this many accepted steps in a row whose line search had to
  /// shorten the step below 1/50, the Levenberg-Marquardt shift is raised (to 10 times its value,
  /// at least 1e-8 of the largest diagonal entry of the tangent); it relaxes again by 10 after
  /// every full step. Without it Newton crawled on indefinite tangents (the 10-per-ring table-1
  /// tube from the stress-free state: hundreds of iterations at steps of 1e-2..1e-5, no
  /// equilibrium at 2 kPa; docs/dpd-quasi-static.md). 0: never.
  int stagnation_steps = 2;
  /// Newton: the sparse factorization of non-symmetric tangents inside the default (direct)
  /// linear strategy (solvers/sparse_direct.h, solvers/linear_strategy.h).
  SolverConfig::LinearSolver linear_solver = SolverConfig::LinearSolver::umfpack;
};

/// Drives a scene to equilibrium at its current loads; fixed DOFs keep their values in x.
/// On return the scene holds the last state (update_state() and compute_forces() done), whether
/// or not it converged; report.converged says which.
class EquilibriumSolver {
 public:
  explicit EquilibriumSolver(EquilibriumOptions options)
      : options_(options) {}
  virtual ~EquilibriumSolver() = default;
  /// "newton" or "fire".
  virtual std::string name() const = 0;
  /// Solves; never throws on divergence (the report says what failed).
  virtual SolveReport solve(Scene& scene, const Constraints& constraints) = 0;
  const EquilibriumOptions& options() const { return options_; }
  EquilibriumOptions& options() { return options_; }

 protected:
  EquilibriumOptions options_;
};

/// Newton-Raphson on the total energy. Each iteration: refresh coefficients (update_state), sparse
/// tangent of the free DOFs from every term (its full tangent where it has one and
/// options.full_load_tangents asks for it, else its Hessian; terms with neither contribute
/// nothing), plus the derivative of the state-dependent coefficients (matrix-free, central
/// differences; newton.cc CoefficientCoupling). The linear strategy (linear_strategy.h; by default
/// make_direct_linear_strategy over the factorization options.linear_solver names) solves for the
/// direction; if it cannot, a diagonal shift mu I is added and increased tenfold
/// (Levenberg-Marquardt). Inexact Newton: linear tolerance min(1e-4, 0.1 r). Backtracking line
/// search: a step length is accepted when every term's check() passes, the energy is finite and
/// either the energy satisfies Armijo's condition or the force-residual norm decreases.
class NewtonSolver : public EquilibriumSolver {
 public:
  using EquilibriumSolver::EquilibriumSolver;
  std::string name() const override { return "newton"; }
  SolveReport solve(Scene& scene, const Constraints& constraints) override;
  /// Replaces the linear strategy (kept across solves, with whatever factorizations it holds;
  /// copies of this solver share it).
  void set_linear_strategy(std::shared_ptr<LinearStrategy> strategy);

 private:
  std::shared_ptr<LinearStrategy> linear_; ///< made on the first solve if not set
};

/// FIRE (Bitzek et al. 2006) with semi-implicit Euler steps, coefficient refresh every iteration.
/// dt_max = sqrt(m_min / k_max), k_max = Scene::stiffness_bound (the stiffest active term),
/// refreshed every 50 iterations; dt starts at dt_max / 4.
class FireSolver : public EquilibriumSolver {
 public:
  using EquilibriumSolver::EquilibriumSolver;
  std::string name() const override { return "fire"; }
  SolveReport solve(Scene& scene, const Constraints& constraints) override;
  /// The maximal step of the last solve (s).
  double last_dt_max() const { return dt_max_; }

 private:
  double dt_max_ = 0.0;
};

/// The solver a SolverConfig asks for (verlet is not a quasi-static method: throws).
/// Newton gets min(max_iterations, 200) iterations per solve.
std::unique_ptr<EquilibriumSolver> make_equilibrium_solver(const SolverConfig& config);

/// The relaxation step FIRE would use for this scene: sqrt(min mass / stiffness_bound).
double relaxation_step(const Scene& scene);

} // namespace mesowall::dpd
