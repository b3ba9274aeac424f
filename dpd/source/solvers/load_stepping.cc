#include <mesowall/dpd/solvers/load_stepping.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace mesowall::dpd {

LoadStep interpolate(const LoadStep& a, const LoadStep& b, double t) {
  LoadStep s;
  s.pressure_kPa = a.pressure_kPa + t * (b.pressure_kPa - a.pressure_kPa);
  s.edge_force_mN = a.edge_force_mN + t * (b.edge_force_mN - a.edge_force_mN);
  s.axial_force_mN = a.axial_force_mN + t * (b.axial_force_mN - a.axial_force_mN);
  const bool ha = std::isfinite(a.axial_stretch), hb = std::isfinite(b.axial_stretch);
  if (ha || hb) {
    const double la = ha ? a.axial_stretch : 1.0, lb = hb ? b.axial_stretch : 1.0;
    s.axial_stretch = hb ? la + t * (lb - la) : (t < 1.0 ? la : b.axial_stretch);
  }
  return s;
}

std::string describe(const LoadStep& load) {
  std::ostringstream s;
  s << "P = " << load.pressure_kPa << " kPa, edge F = " << load.edge_force_mN
    << " mN, axial F = " << load.axial_force_mN << " mN, lambda_z = ";
  if (std::isfinite(load.axial_stretch))
    s << load.axial_stretch;
  else
    s << "free";
  return s.str();
}

namespace {
/// Restores a solver's iteration limit on scope exit.
struct IterationLimitGuard {
  EquilibriumSolver& solver;
  int saved;
  ~IterationLimitGuard() { solver.options().max_iterations = saved; }
};
} // namespace

LoadStepOutcome solve_load_step(Scene& scene, EquilibriumSolver& solver, const LoadApplier& apply,
                                const LoadStep& from, const LoadStep& to, int step_index,
                                int max_cuts, bool verbose) {
  LoadStepOutcome out;
  Particles& p = scene.particles;
  Positions x_saved = p.x;
  double t = 0.0, dt = 1.0;
  int cuts_in_a_row = 0;
  Constraints constraints;
  // Limits (load_stepping.h): the first attempt gets the solver's own iteration limit N; after a
  // failure every attempt gets retry_iterations; the load step fails after max_cuts cuts in a
  // row (minimum increment) or 2 max_cuts cuts in all: at most N + 2 max_cuts retry_iterations
  // iterations.
  const IterationLimitGuard guard{solver, solver.options().max_iterations};
  const int first_iterations = std::max(1, guard.saved);
  const int retry_iterations = std::min(first_iterations, std::max(20, first_iterations / 8));
  while (t < 1.0) {
    const double t_next = std::min(1.0, t + dt);
    const LoadStep current = interpolate(from, to, t);
    const LoadStep target = t_next >= 1.0 ? to : interpolate(from, to, t_next);
    x_saved = p.x;
    constraints.resize(p.size());
    apply(scene, target, current, constraints);
    solver.options().max_iterations = out.n_cuts == 0 ? first_iterations : retry_iterations;
    SolveReport rep = solver.solve(scene, constraints);
    out.iterations += rep.iterations;
    if (rep.converged) {
      t = t_next;
      ++out.n_substeps;
      cuts_in_a_row = 0;
      dt = std::min(2.0 * dt, 1.0);
      out.report = rep;
      continue;
    }
    ++out.n_cuts;
    ++cuts_in_a_row;
    if (verbose)
      std::cerr << "  load step " << step_index << ": sub-load " << t_next << " failed ("
                << rep.failure << "), cutting the increment to " << 0.5 * dt << "\n";
    // Restore the last converged state (and its loads and coefficients).
    p.x = x_saved;
    p.v.setZero();
    constraints.resize(p.size());
    apply(scene, current, current, constraints);
    scene.update_state();
    scene.compute_forces();
    const double min_increment = std::ldexp(1.0, -max_cuts);
    const bool too_small = cuts_in_a_row > max_cuts || 0.5 * dt < min_increment * (1.0 - 1e-12);
    const bool too_many = out.n_cuts > 2 * max_cuts;
    if (too_small || too_many) {
      std::ostringstream s;
      s << "load step " << step_index << " (" << describe(to) << ") did not converge after "
        << out.n_cuts << " step cuts and " << out.iterations << " " << solver.name()
        << " iterations (";
      if (too_small)
        s << "the increment reached its minimum 2^-" << max_cuts << " of the step";
      else
        s << "more than " << 2 * max_cuts << " cuts";
      s << "); last attempt from sub-load " << t << " to " << t_next << " with " << solver.name()
        << ": " << rep.failure;
      out.report = rep;
      throw DivergenceError(s.str(), step_index);
    }
    dt *= 0.5;
  }
  return out;
}

} // namespace mesowall::dpd
