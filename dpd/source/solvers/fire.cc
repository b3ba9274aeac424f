#include <mesowall/dpd/solvers/equilibrium.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace mesowall::dpd {

double relaxation_step(const Scene& scene) {
  const double k = scene.stiffness_bound(scene.particles.x);
  const double m = scene.particles.mass.size() ? scene.particles.mass.minCoeff() : 1.0;
  if (!(k > 0.0) || !std::isfinite(k))
    return std::isfinite(k) ? 1.0 : 0.0;
  return std::sqrt(m / k);
}

SolveReport FireSolver::solve(Scene& scene, const Constraints& constraints) {
  // FIRE parameters (Bitzek et al., PRL 97, 170201, 2006).
  constexpr int n_min = 5;
  constexpr double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
  SolveReport report;
  Particles& p = scene.particles;
  const Eigen::Index n = p.size();
  Eigen::RowVectorXd inv_mass = p.mass.cwiseInverse().transpose();

  scene.update_state();
  double energy = scene.compute_forces();
  constraints.zero_fixed(p.v);
  double scale = load_scale(scene, constraints);
  Residual res = measure_residual(scene, constraints, scale);
  const double initial = res.relative;
  auto fill = [&](int it) { report.record(it, res, energy); };
  fill(0);
  if (!res.finite || !std::isfinite(energy)) {
    report.failure = "iteration 0: " + diagnose(scene, p.x, &constraints).str();
    return report;
  }
  dt_max_ = relaxation_step(scene);
  if (!(dt_max_ > 0.0)) {
    report.failure =
        "iteration 0: no finite stiffness bound; " + diagnose(scene, p.x, &constraints).str();
    return report;
  }
  double dt = 0.25 * dt_max_;
  double alpha = alpha_start;
  int n_positive = 0;
  p.v.setZero(3, n);
  Positions f(3, n);

  for (int it = 1; it <= options_.max_iterations; ++it) {
    if (res.relative <= options_.tolerance) {
      // Confirm against a fresh scale (reactions change during the relaxation).
      scale = load_scale(scene, constraints);
      res = measure_residual(scene, constraints, scale);
      fill(it - 1);
      if (res.relative <= options_.tolerance) {
        report.converged = true;
        return report;
      }
    }
    f = p.f;
    constraints.zero_fixed(f);
    const double power = f.cwiseProduct(p.v).sum();
    if (power > 0.0) {
      const double vn = p.v.norm(), fn = f.norm();
      if (fn > 0.0)
        p.v = (1.0 - alpha) * p.v + (alpha * vn / fn) * f;
      if (++n_positive > n_min) {
        dt = std::min(dt * f_inc, dt_max_);
        alpha *= f_alpha;
      }
    } else {
      p.x -= 0.5 * dt * p.v; // FIRE 2.0 correction: step back half an update
      p.v.setZero();
      dt *= f_dec;
      alpha = alpha_start;
      n_positive = 0;
    }
    p.v += dt * (f.array().rowwise() * inv_mass.array()).matrix();
    constraints.zero_fixed(p.v);
    p.x += dt * p.v;

    scene.update_state();
    energy = scene.compute_forces();
    if (it % 50 == 0) {
      dt_max_ = relaxation_step(scene);
      dt = std::min(dt, dt_max_);
      scale = load_scale(scene, constraints);
      if (const auto msg = first_check_failure(scene, p.x); !msg.empty()) {
        fill(it);
        report.failure =
            "iteration " + std::to_string(it) + ": state outside the domain of term " + msg;
        return report;
      }
    }
    res = measure_residual(scene, constraints, scale);
    fill(it);
    if (options_.verbose && it % 1000 == 0)
      std::cerr << "  fire " << it << ": residual " << res.relative << ", dt " << dt << "\n";
    if (!res.finite || !std::isfinite(energy)) {
      report.failure =
          "iteration " + std::to_string(it) + ": " + diagnose(scene, p.x, &constraints).str();
      return report;
    }
    if (res.relative > 1e8 * std::max(initial, options_.tolerance)) {
      report.failure = "iteration " + std::to_string(it) + ": residual grew to " +
                       std::to_string(res.relative) + "; " +
                       diagnose(scene, p.x, &constraints).str();
      return report;
    }
  }
  scale = load_scale(scene, constraints);
  res = measure_residual(scene, constraints, scale);
  fill(options_.max_iterations);
  if (res.relative <= options_.tolerance) {
    report.converged = true;
    return report;
  }
  std::ostringstream s;
  s << "iteration " << options_.max_iterations << ": not converged (residual " << res.relative
    << " > tolerance " << options_.tolerance << "); " << diagnose(scene, p.x, &constraints).str();
  report.failure = s.str();
  return report;
}

} // namespace mesowall::dpd
