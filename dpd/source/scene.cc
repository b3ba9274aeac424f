#include <mesowall/dpd/scene.h>

namespace mesowall::dpd {

void Scene::update_state() {
  if (thickness_model) {
    thickness_model(particles.x, particles.thickness, triangle_thickness);
    for (auto& term : terms)
      term->update_coefficients_with(particles, triangle_thickness);
  } else {
    for (auto& term : terms)
      term->update_coefficients(particles);
  }
}

double Scene::compute_forces() {
  particles.f.setZero(3, particles.x.cols());
  double e = 0.0;
  for (const auto& term : terms) {
    term->add_forces(particles.x, particles.f);
    e += term->energy(particles.x);
  }
  return e;
}

double Scene::energy(const Positions& x) const {
  double e = 0.0;
  for (const auto& term : terms)
    e += term->energy(x);
  return e;
}

double Scene::stiffness_bound(const Positions& x) const {
  double k = 0.0;
  for (const auto& term : terms)
    k = std::max(k, term->stiffness_bound(x));
  return k;
}

std::string Scene::stiffest_term(const Positions& x) const {
  double k = -1.0;
  std::string name;
  for (const auto& term : terms) {
    const double kt = term->stiffness_bound(x);
    if (kt > k) {
      k = kt;
      name = term->name();
    }
  }
  return name;
}

void Scene::external_forces(const Positions& x, Positions& f) const {
  f.setZero(3, x.cols());
  for (const auto& term : terms)
    if (!term->is_internal())
      term->add_forces(x, f);
}

ForceTerm* Scene::find_term(const std::string& name) const {
  for (const auto& term : terms)
    if (term->name() == name)
      return term.get();
  return nullptr;
}

std::string Scene::term_list() const {
  std::string s;
  for (const auto& term : terms)
    s += (s.empty() ? "" : ", ") + term->name();
  return s;
}

} // namespace mesowall::dpd
