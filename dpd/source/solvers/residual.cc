#include <mesowall/dpd/solvers/residual.h>

#include <cmath>
#include <sstream>

namespace mesowall::dpd {

double load_scale(const Scene& scene, const Constraints& constraints) {
  const Eigen::Index n = scene.particles.size();
  Positions fext;
  scene.external_forces(scene.particles.x, fext);
  double s = scene.force_unit;
  const Positions& f = scene.particles.f;
  for (Eigen::Index i = 0; i < n; ++i) {
    s = std::max(s, fext.col(i).norm());
    double r2 = 0.0;
    for (int c = 0; c < 3; ++c)
      if (constraints.is_fixed(static_cast<int>(i), c))
        r2 += f(c, i) * f(c, i);
    s = std::max(s, std::sqrt(r2));
  }
  return s;
}

Residual measure_residual(const Scene& scene, const Constraints& constraints, double scale) {
  Residual r;
  r.load_scale = scale;
  const Positions& f = scene.particles.f;
  const Eigen::Index n = f.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (int c = 0; c < 3; ++c)
      if (!constraints.is_fixed(static_cast<int>(i), c))
        r2 += f(c, i) * f(c, i);
    if (!std::isfinite(r2)) {
      r.finite = false;
      r.worst_particle = static_cast<int>(i);
      r.max_free_force = std::numeric_limits<double>::infinity();
      break;
    }
    if (r2 > r.max_free_force * r.max_free_force) {
      r.max_free_force = std::sqrt(r2);
      r.worst_particle = static_cast<int>(i);
    }
  }
  r.relative = r.max_free_force / scale;
  return r;
}

Residual measure_residual(const Scene& scene, const Constraints& constraints) {
  return measure_residual(scene, constraints, load_scale(scene, constraints));
}

std::string Diagnosis::str() const {
  std::ostringstream s;
  s << "term '" << (term.empty() ? "?" : term) << "'";
  if (particle >= 0)
    s << ", particle " << particle;
  if (!message.empty())
    s << ": " << message;
  return s.str();
}

std::string first_check_failure(const Scene& scene, const Positions& x) {
  for (const auto& term : scene.terms)
    if (auto msg = term->check(x))
      return term->name() + ": " + *msg;
  return {};
}

Diagnosis diagnose(const Scene& scene, const Positions& x, const Constraints* constraints) {
  Diagnosis d;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    if (!x.col(i).allFinite()) {
      d.particle = static_cast<int>(i);
      d.message = "non-finite position";
      return d;
    }
  for (const auto& term : scene.terms)
    if (auto msg = term->check(x)) {
      d.term = term->name();
      d.message = *msg;
      return d;
    }
  Positions f(3, x.cols());
  for (const auto& term : scene.terms) {
    f.setZero();
    term->add_forces(x, f);
    for (Eigen::Index i = 0; i < x.cols(); ++i)
      if (!f.col(i).allFinite()) {
        d.term = term->name();
        d.particle = static_cast<int>(i);
        d.message = "non-finite force";
        return d;
      }
    if (!std::isfinite(term->energy(x))) {
      d.term = term->name();
      d.message = "non-finite energy";
      return d;
    }
  }
  // Nothing locally wrong: report the particle with the largest free force and the term that
  // pushes it hardest.
  Positions total = Positions::Zero(3, x.cols());
  for (const auto& term : scene.terms)
    term->add_forces(x, total);
  if (constraints)
    constraints->zero_fixed(total);
  Eigen::Index worst = 0;
  total.colwise().norm().maxCoeff(&worst);
  d.particle = static_cast<int>(worst);
  double best = -1.0;
  for (const auto& term : scene.terms) {
    f.setZero();
    term->add_forces(x, f);
    const double fi = f.col(worst).norm();
    if (fi > best) {
      best = fi;
      d.term = term->name();
    }
  }
  std::ostringstream s;
  s << "largest free force " << total.col(worst).norm() << " mN (largest contribution " << best
    << " mN)";
  d.message = s.str();
  return d;
}

} // namespace mesowall::dpd
