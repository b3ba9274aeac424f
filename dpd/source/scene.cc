#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/threads.h>

#include <algorithm>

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
  if (grouped())
    return threaded_forces(particles.x, particles.f, true);
  particles.f.setZero(3, particles.x.cols());
  double e = 0.0;
  for (const auto& term : terms) {
    term->add_forces(particles.x, particles.f);
    e += term->energy(particles.x);
  }
  return e;
}

void Scene::forces(const Positions& x, Positions& f) const {
  if (grouped()) {
    threaded_forces(x, f, false);
    return;
  }
  f.setZero(3, x.cols());
  for (const auto& term : terms)
    term->add_forces(x, f);
}

double Scene::energy(const Positions& x) const {
  if (grouped()) {
    const std::vector<Job> js = jobs(false, false);
    std::vector<double> e(js.size(), 0.0);
    parallel_for_each(js.size(), [&](std::size_t j) {
      const ForceTerm& t = *terms[js[j].term];
      e[j] = js[j].group < 0 ? t.energy(x) : t.energy_group(x, static_cast<std::size_t>(js[j].group));
    });
    return sum_by_term(js, e);
  }
  double e = 0.0;
  for (const auto& term : terms)
    e += term->energy(x);
  return e;
}

bool Scene::hessian(const Positions& x, bool full_load_tangents, Triplets& out) const {
  out.clear();
  bool symmetric = true;
  if (!grouped()) {
    for (const auto& term : terms) {
      if (full_load_tangents && term->has_full_tangent()) {
        term->add_full_tangent(x, out);
        symmetric = false;
      } else if (term->has_hessian()) {
        term->add_hessian(x, out);
      }
    }
    return symmetric;
  }
  const std::vector<Job> js = jobs(true, full_load_tangents);
  job_triplets_.resize(std::max(job_triplets_.size(), js.size()));
  parallel_for_each(js.size(), [&](std::size_t j) {
    const ForceTerm& t = *terms[js[j].term];
    Triplets& h = job_triplets_[j];
    h.clear();
    if (full_load_tangents && t.has_full_tangent())
      t.add_full_tangent(x, h);
    else if (js[j].group < 0)
      t.add_hessian(x, h);
    else
      t.add_hessian_group(x, h, static_cast<std::size_t>(js[j].group));
  });
  std::vector<std::size_t> offset(js.size() + 1, 0);
  for (std::size_t j = 0; j < js.size(); ++j) {
    offset[j + 1] = offset[j] + job_triplets_[j].size();
    if (full_load_tangents && terms[js[j].term]->has_full_tangent())
      symmetric = false;
  }
  out.resize(offset.back());
  parallel_for_each(js.size(), [&](std::size_t j) {
    std::copy(job_triplets_[j].begin(), job_triplets_[j].end(),
              out.begin() + static_cast<std::ptrdiff_t>(offset[j]));
  });
  return symmetric;
}

void Scene::set_block_size(int block_size) {
  block_size_ = block_size;
  partitioned_terms_.clear();
  term_grouped_.clear();
  blocks_ = BlockPartition{};
}

const BlockPartition& Scene::partition() const {
  grouped();
  return blocks_;
}

bool Scene::grouped() const {
  bool same = partitioned_terms_.size() == terms.size() &&
              blocks_.block.size() == static_cast<std::size_t>(particles.x.cols());
  for (std::size_t t = 0; same && t < terms.size(); ++t)
    same = partitioned_terms_[t] == terms[t].get();
  if (!same) {
    blocks_ = mesh.X0.cols() == particles.x.cols() ? partition_particles(mesh, block_size_)
                                                   : BlockPartition{};
    blocks_.block.resize(static_cast<std::size_t>(particles.x.cols()), 0);
    partitioned_terms_.resize(terms.size());
    term_grouped_.assign(terms.size(), 0);
    for (std::size_t t = 0; t < terms.size(); ++t) {
      partitioned_terms_[t] = terms[t].get();
      if (blocks_.n_blocks > 1)
        term_grouped_[t] = terms[t]->partition(blocks_) ? 1 : 0;
    }
  }
  return blocks_.n_blocks > 1;
}

std::vector<Scene::Job> Scene::jobs(bool hessian_only, bool full_load_tangents) const {
  std::vector<Job> js;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const ForceTerm& term = *terms[t];
    const bool full = full_load_tangents && term.has_full_tangent();
    if (hessian_only && !full && !term.has_hessian())
      continue;
    if (term_grouped_[t] && !full) {
      for (std::size_t g = 0; g < blocks_.n_groups(); ++g)
        js.push_back({t, static_cast<long>(g)});
    } else {
      js.push_back({t, -1});
    }
  }
  return js;
}

double Scene::sum_by_term(const std::vector<Job>& js, const std::vector<double>& e) const {
  double total = 0.0;
  for (std::size_t j = 0; j < js.size();) {
    double et = 0.0;
    const std::size_t t = js[j].term;
    for (; j < js.size() && js[j].term == t; ++j)
      et += e[j];
    total += et;
  }
  return total;
}

double Scene::threaded_forces(const Positions& x, Positions& f, bool with_energy) const {
  f.setZero(3, x.cols());
  const std::vector<Job> js = with_energy ? jobs(false, false) : std::vector<Job>{};
  std::vector<double> e(js.size(), 0.0);
  std::vector<std::size_t> first(terms.size(), 0); // first job of each term
  for (std::size_t j = js.size(); j-- > 0;)
    first[js[j].term] = j;
  // group g of every grouped term (and its energy)
  const auto run_group = [&](std::size_t g) {
    for (std::size_t t = 0; t < terms.size(); ++t) {
      if (!term_grouped_[t])
        continue;
      terms[t]->add_forces_group(x, f, g);
      if (with_energy)
        e[first[t] + g] = terms[t]->energy_group(x, g);
    }
  };
  // the terms that are not grouped, in term order, into their own buffer: one more task of the
  // interior pass (task 0, started first)
  const bool ungrouped = std::count(term_grouped_.begin(), term_grouped_.end(), 0) > 0;
  if (ungrouped)
    ungrouped_forces_.setZero(3, x.cols());
  const auto run_ungrouped = [&] {
    for (std::size_t t = 0; t < terms.size(); ++t) {
      if (term_grouped_[t])
        continue;
      terms[t]->add_forces(x, ungrouped_forces_);
      if (with_energy)
        e[first[t]] = terms[t]->energy(x);
    }
  };
  const int nb = blocks_.n_blocks;
  const std::size_t shift = ungrouped ? 1 : 0;
  parallel_for_each(static_cast<std::size_t>(nb) + shift, [&](std::size_t k) {
    if (k < shift)
      run_ungrouped();
    else
      run_group(k - shift);
  });
  parallel_for_each(static_cast<std::size_t>(nb / 2),
                    [&](std::size_t k) { run_group(blocks_.seam_group(static_cast<int>(2 * k))); });
  parallel_for_each(static_cast<std::size_t>((nb - 1) / 2), [&](std::size_t k) {
    run_group(blocks_.seam_group(static_cast<int>(2 * k + 1)));
  });
  run_group(blocks_.rest_group());
  if (ungrouped)
    parallel_chunks(static_cast<std::size_t>(f.size()), 4 * refresh_chunk,
                    [&](std::size_t i0, std::size_t i1) {
                      double* fp = f.data();
                      const double* u = ungrouped_forces_.data();
                      for (std::size_t i = i0; i < i1; ++i)
                        fp[i] += u[i];
                    });
  return with_energy ? sum_by_term(js, e) : 0.0;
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
