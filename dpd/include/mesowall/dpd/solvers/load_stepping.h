#pragma once
/// @file load_stepping.h
/// @brief Load stepping with automatic step cutting over a quasi-static load path.

#include <mesowall/dpd/solvers/equilibrium.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace mesowall::dpd {

/// A load step that could not be brought to equilibrium (after all permitted cuts). The message
/// names the load step, the iteration, the term and the particle.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(const std::string& message, int load_step)
      : std::runtime_error(message)
      , load_step_(load_step) {}
  /// Index of the load step in the load path.
  int load_step() const { return load_step_; }

 private:
  int load_step_;
};

/// Puts a load into a scene: sets the term loads (pressure, edge forces), writes prescribed
/// positions into particles.x and sets the constraints. `previous` is the load of the current
/// (converged) state, so that a prescribed stretch can map the free particles affinely as an
/// initial guess.
using LoadApplier = std::function<void(Scene& scene, const LoadStep& load, const LoadStep& previous,
                                       Constraints& constraints)>;

/// Linear interpolation of two loads (t in [0, 1]); a NaN stretch interpolates from 1 when only
/// one end prescribes it, and stays NaN when neither does.
LoadStep interpolate(const LoadStep& a, const LoadStep& b, double t);

/// One-line description of a load ("P = 12 kPa, F = 0 mN, lambda_z = free").
std::string describe(const LoadStep& load);

/// What one load step took.
struct LoadStepOutcome {
  SolveReport report; ///< of the final (full-load) solve
  int iterations = 0; ///< summed over all sub-steps and failed attempts
  int n_substeps = 0; ///< converged sub-steps (1 if no cut was needed)
  int n_cuts = 0;     ///< failed attempts that were cut
};

/// Brings the scene from its converged state at load `from` to equilibrium at `to`. On a failed
/// solve (non-finite forces, check() failure, residual growth, no convergence) the state is
/// restored and the increment halved (after a success it doubles again, up to the whole step).
/// Bounded so that a failing run stops quickly: the first attempt gets the solver's own iteration
/// limit N, every attempt after a failure min(N, max(20, N/8)) iterations (a cut sub-step starts
/// near its equilibrium: Newton needs a few iterations there, not N), and the load step fails
/// when the increment would fall below 2^-max_cuts of the step (more than max_cuts cuts in a
/// row) or after more than 2 max_cuts cuts in all: at most N + 2 max_cuts min(N, max(20, N/8))
/// iterations (600 for Newton's N = 200 and max_cuts = 8; it was up to 49 N before).
/// Throws DivergenceError (naming step_index, the number of cuts and iterations, which limit was
/// hit, and the last attempt's failure with its iteration, term and particle); the scene is then
/// left at the last converged sub-step and nothing of the failed step is reported converged. The
/// solver's iteration limit is restored on return.
LoadStepOutcome solve_load_step(Scene& scene, EquilibriumSolver& solver, const LoadApplier& apply,
                                const LoadStep& from, const LoadStep& to, int step_index,
                                int max_cuts = 8, bool verbose = false);

} // namespace mesowall::dpd
