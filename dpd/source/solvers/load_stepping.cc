#include <mesowall/dpd/solvers/load_stepping.h>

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

LoadStepOutcome solve_load_step(Scene& scene, EquilibriumSolver& solver, const LoadApplier& apply,
                                const LoadStep& from, const LoadStep& to, int step_index,
                                int max_cuts, bool verbose) {
  LoadStepOutcome out;
  Particles& p = scene.particles;
  Positions x_saved = p.x;
  double t = 0.0, dt = 1.0;
  int cuts_in_a_row = 0;
  Constraints constraints;
  while (t < 1.0) {
    const double t_next = std::min(1.0, t + dt);
    const LoadStep current = interpolate(from, to, t);
    const LoadStep target = t_next >= 1.0 ? to : interpolate(from, to, t_next);
    x_saved = p.x;
    constraints.resize(p.size());
    apply(scene, target, current, constraints);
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
    if (cuts_in_a_row > max_cuts || 0.5 * dt < min_increment * (1.0 - 1e-12) ||
        out.n_cuts > 4 * max_cuts + 16) {
      std::ostringstream s;
      s << "load step " << step_index << " (" << describe(to) << ") did not converge after "
        << out.n_cuts << " step cuts (smallest increment 2^-" << max_cuts
        << " of the step); last attempt from sub-load " << t << " to " << t_next << " with "
        << solver.name() << ": " << rep.failure;
      out.report = rep;
      throw DivergenceError(s.str(), step_index);
    }
    dt *= 0.5;
  }
  return out;
}

} // namespace mesowall::dpd
