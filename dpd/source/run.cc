#include <mesowall/dpd/run.h>
#include <mesowall/dpd/threads.h>

#include <mesowall/dpd/io/vtk.h>
#include <mesowall/dpd/observables/observables.h>
#include <mesowall/dpd/solvers/equilibrium.h>
#include <mesowall/dpd/solvers/residual.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

bool is_tube(const Scene& scene) {
  return scene.config.geometry.kind == GeometryConfig::Kind::tube;
}

const std::vector<int>& group(const Scene& scene, const char* name) {
  const auto it = scene.mesh.topology.groups.find(name);
  if (it == scene.mesh.topology.groups.end() || it->second.empty())
    throw std::runtime_error(std::string("run: mesh has no particle group '") + name + "'");
  return it->second;
}

/// Index (into regions.rings) of the ring nearest the middle of the tube.
int middle_ring(const TubeRegions& r) {
  const double zc = 0.5 * (r.z_min0 + r.z_max0);
  int best = 0;
  for (int k = 1; k < static_cast<int>(r.ring_z0.size()); ++k)
    if (std::abs(r.ring_z0[static_cast<std::size_t>(k)] - zc) <
        std::abs(r.ring_z0[static_cast<std::size_t>(best)] - zc))
      best = k;
  return best;
}

/// r if the end-load increment from b to c is r times the one from a to b (r in (0, 4], every load
/// component scaled by its largest magnitude, colinear to 1e-3), else 0: the load-step predictor
/// extrapolates only along a straight load path.
double increment_ratio(const LoadStep& a, const LoadStep& b, const LoadStep& c) {
  const bool sa = std::isfinite(a.axial_stretch), sb = std::isfinite(b.axial_stretch),
             sc = std::isfinite(c.axial_stretch);
  if (sa != sb || sb != sc)
    return 0.0;
  const double va[4] = {a.pressure_kPa, a.edge_force_mN, a.axial_force_mN,
                        sa ? a.axial_stretch : 0.0};
  const double vb[4] = {b.pressure_kPa, b.edge_force_mN, b.axial_force_mN,
                        sb ? b.axial_stretch : 0.0};
  const double vc[4] = {c.pressure_kPa, c.edge_force_mN, c.axial_force_mN,
                        sc ? c.axial_stretch : 0.0};
  double d1[4], d2[4], n11 = 0.0, n12 = 0.0, n22 = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double s = std::max({std::abs(va[i]), std::abs(vb[i]), std::abs(vc[i])});
    d1[i] = s > 0.0 ? (vb[i] - va[i]) / s : 0.0;
    d2[i] = s > 0.0 ? (vc[i] - vb[i]) / s : 0.0;
    n11 += d1[i] * d1[i];
    n12 += d1[i] * d2[i];
    n22 += d2[i] * d2[i];
  }
  if (!(n11 > 0.0) || !(n22 > 0.0))
    return 0.0;
  const double r = n12 / n11;
  double off = 0.0;
  for (int i = 0; i < 4; ++i)
    off += (d2[i] - r * d1[i]) * (d2[i] - r * d1[i]);
  return r > 0.0 && r <= 4.0 && off <= 1e-6 * n22 ? r : 0.0;
}

/// Load-step predictor (RunOptions::predictor): puts x_last + r (x_last - x_last2) on the free
/// DOFs when its relative force residual under the loads `to` is below that of x_last; otherwise
/// leaves x_last. Returns true if the extrapolated state was kept. The scene is left refreshed.
bool predict_state(Scene& scene, const LoadApplier& apply, const LoadStep& from, const LoadStep& to,
                   const Positions& x_last, const Positions& x_last2, double r) {
  Particles& p = scene.particles;
  Constraints c;
  c.resize(p.size());
  p.x = x_last;
  apply(scene, to, from, c);
  scene.update_state();
  scene.compute_forces();
  const Residual r_last = measure_residual(scene, c);
  const Positions x_start = p.x; // x_last as the solver would start from it
  double* xp = p.x.data();
  const double *x1 = x_last.data(), *x2 = x_last2.data();
  for (std::size_t k = 0; k < c.fixed.size(); ++k)
    if (!c.fixed[k])
      xp[k] += r * (x1[k] - x2[k]);
  apply(scene, to, from, c);
  bool keep = first_check_failure(scene, p.x).empty();
  if (keep) {
    scene.update_state();
    const double e = scene.compute_forces();
    const Residual r_pred = measure_residual(scene, c);
    keep = r_pred.finite && std::isfinite(e) && r_last.finite && r_pred.relative < r_last.relative;
  }
  if (!keep) {
    p.x = x_start;
    scene.update_state();
    scene.compute_forces();
  }
  return keep;
}

/// Axial sum of the total force (internal + external terms) on the particles above the cut:
/// zero at exact equilibrium. It is the part of the measured middle-section force that is only
/// the Newton residual, i.e. the accuracy to which that force is known in this state.
double section_residual(const Scene& scene, double z_cut) {
  const Positions& x = scene.particles.x;
  Positions f = Positions::Zero(3, x.cols());
  for (const auto& term : scene.terms)
    term->add_forces(x, f);
  double s = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    if (scene.mesh.X0(2, i) > z_cut)
      s += f(2, i);
  return s;
}

/// Root find of g(end force) = middle-section force - target, g increasing with slope ~1 (the
/// end-ring force minus the axial pressure load on the end transitions reaches the middle).
/// Secant steps inside a bracket [lo, hi] with g(lo) < 0 < g(hi) once one is known; a step that
/// leaves the bracket (or a secant slope that is not positive and finite) is replaced by the
/// bracket's midpoint (or by the fixed-point step of slope 1 while there is no bracket).
class EndForceRootFind {
 public:
  /// The next end force after measuring g(fa) = err.
  double next(double fa, double err) {
    if (err < 0 && (!has_lo_ || fa > lo_))
      lo_ = fa, has_lo_ = true;
    if (err > 0 && (!has_hi_ || fa < hi_))
      hi_ = fa, has_hi_ = true;
    double slope = 1.0; // d(end force)/d(section force)
    if (has_prev_ && std::abs(err - err_prev_) > 0.0) {
      const double s = (fa - fa_prev_) / (err - err_prev_);
      if (std::isfinite(s) && s > 0.05 && s < 20.0)
        slope = s;
    }
    fa_prev_ = fa;
    err_prev_ = err;
    has_prev_ = true;
    double x = fa - slope * err;
    if (has_lo_ && has_hi_ && !(x > lo_ && x < hi_))
      x = 0.5 * (lo_ + hi_);
    return x;
  }

 private:
  bool has_lo_ = false, has_hi_ = false, has_prev_ = false;
  double lo_ = 0, hi_ = 0, fa_prev_ = 0, err_prev_ = 0;
};

/// One quasi-static run along a scene's load path, in the steps run() calls: the table's
/// columns, then per load step the solve (predictor, cuts, redo from the last converged state),
/// the middle-section control of the end loads (conventions §3 "Measurement") and the row of the
/// table.
class QuasiStaticRun {
 public:
  QuasiStaticRun(Scene& scene, const RunOptions& options)
      : scene_(scene)
      , options_(options)
      , config_(scene.config)
      , verbose_(options.verbose || scene.config.solver.verbose)
      , tube_(is_tube(scene))
      , solver_(make_equilibrium_solver(scene.config.solver))
      , apply_(make_load_applier(scene)) {
    if (options.linear_strategy)
      if (auto* newton = dynamic_cast<NewtonSolver*>(solver_.get()))
        newton->set_linear_strategy(options.linear_strategy);
  }

  DpdRun run() {
    const auto t0 = std::chrono::steady_clock::now();
    describe_scene();
    set_columns();
    set_regions();
    scene_.update_state();
    scene_.compute_forces();
    const auto& path = config_.load_path;
    for (std::size_t k = 0; k < path.size(); ++k) {
      Step step = begin_step(k);
      try {
        solve_or_stiffen(step);
        control_middle_section(step);
        stiffen_binding(step);
      } catch (const DivergenceError& e) {
        run_.failure = e.what();
        if (binding_)
          run_.binding_stiffness = binding_->stiffness();
        run_.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (verbose_)
          std::cerr << "run '" << config_.name << "' stopped: " << run_.failure << "\n";
        if (options_.throw_on_failure)
          throw;
        return run_;
      }
      record(step);
    }
    run_.completed = true;
    if (binding_)
      run_.binding_stiffness = binding_->stiffness();
    run_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (verbose_)
      std::cerr << "run '" << config_.name << "': " << path.size() << " steps, " << run_.n_particles
                << " particles, " << run_.wall_seconds << " s (" << run_.method << ")\n";
    return run_;
  }

 private:
  /// One load step: the requested loads, the loads applied at the ends (corrected by the
  /// middle-section control), and the solver's outcome.
  struct Step {
    std::size_t k = 0;
    LoadStep load, applied;
    bool prescribed = false;    // a tube with a prescribed axial stretch
    bool match_stretch = false; // the middle-third stretch is controlled
    bool match_force = false;   // the middle-section force is controlled
    LoadStepOutcome out;
    int n_match = 0;
  };

  void describe_scene() {
    run_.n_particles = scene_.particles.size();
    run_.n_matrix_particles = scene_.mesh.n_matrix_particles();
    run_.n_fibre_particles = scene_.mesh.n_fibre_particles();
    run_.terms = scene_.term_list();
    run_.method = solver_->name();
    if (!options_.vtk_directory.empty())
      vtk_ = std::make_unique<VtkSeriesWriter>(options_.vtk_directory);
  }

  /// The table's columns; the load that varies along the path comes first.
  void set_columns() {
    const auto& path = config_.load_path;
    auto varies = [&](auto get) {
      for (const auto& s : path)
        if (get(s) != get(path.front()))
          return true;
      return false;
    };
    std::string first = tube_ ? "P_kPa" : "F_mN";
    if (tube_ && !path.empty() && !varies([](const LoadStep& s) { return s.pressure_kPa; }) &&
        varies([](const LoadStep& s) { return s.axial_force_mN; })) {
      first = "F_mN";
      force_first_ = true;
    }
    if (tube_) {
      run_.table.columns = {first};
      if (force_first_)
        run_.table.columns.push_back("P_kPa");
      for (const char* c : {"lambda_theta", "lambda_z", "outer_diameter_mm", "r_in_mm",
                            "thickness_mm", "axial_force_mN", "axial_force_closed_mN",
                            "end_axial_force_mN", "end_stretch", "iterations", "residual"})
        run_.table.columns.push_back(c);
    } else {
      run_.table.columns = {"F_mN",         "lambda_x",   "lambda_y",
                            "thickness_mm", "iterations", "residual"};
    }
  }

  /// Measurement regions, and the middle section of a tube.
  void set_regions() {
    if (tube_) {
      tregions_ = std::make_unique<TubeRegions>(tube_regions(scene_.mesh));
      zmax_ = &scene_.mesh.topology.groups.at("z_max");
      z_cut_ = middle_section_z(*tregions_);
    } else {
      sregions_ = std::make_unique<SheetRegions>(sheet_regions(scene_.mesh));
    }
    has_edges_ = scene_.find_term("edge_forces") != nullptr;
    binding_ = dynamic_cast<FibreMatrixBinding*>(scene_.find_term("fibre_matrix_binding"));
    if (binding_)
      k_default_ = binding_->stiffness();
    force_tol_scale_ = std::max(scene_.force_unit, 1e-12);
  }

  /// The loads of step k and the end loads that start its middle-section control: a prescribed
  /// lambda_z and an axial force refer to the middle third of the tube, so the end-to-end stretch
  /// / end-ring force starts from the ratio / offset of the last step.
  Step begin_step(std::size_t k) const {
    Step s;
    s.k = k;
    s.load = config_.load_path[k];
    s.prescribed = tube_ && std::isfinite(s.load.axial_stretch);
    s.match_stretch = options_.match_middle_section && s.prescribed;
    s.match_force = options_.match_middle_section && tube_ && !s.prescribed && has_edges_;
    s.applied = s.load;
    if (s.match_stretch)
      s.applied.axial_stretch = 1.0 + stretch_ratio_ * (s.load.axial_stretch - 1.0);
    if (s.match_force)
      s.applied.axial_force_mN = s.load.axial_force_mN + force_offset_;
    return s;
  }

  /// Equilibrium under the step's end loads: from the predicted state when the predictor applies,
  /// redone from the last converged state if that fails.
  void solve(Step& s) {
    const int k = static_cast<int>(s.k);
    const double ratio = options_.predictor && n_converged_ >= 2
                             ? increment_ratio(previous2_, previous_, s.applied)
                             : 0.0;
    const bool predicted = ratio > 0.0 && predict_state(scene_, apply_, previous_, s.applied,
                                                        x_last_, x_last2_, ratio);
    try {
      s.out = solve_load_step(scene_, *solver_, apply_, previous_, s.applied, k, options_.max_cuts,
                              verbose_);
    } catch (const DivergenceError& e) {
      if (!predicted)
        throw;
      if (verbose_)
        std::cerr << "  load step " << k << ": failed from the predicted state (" << e.what()
                  << "), redone from the last converged state\n";
      restore_state(x_last_, previous_);
      s.out = solve_load_step(scene_, *solver_, apply_, previous_, s.applied, k, options_.max_cuts,
                              verbose_);
    }
  }

  /// Corrects the end loads until the middle-third lambda_z (secant on the end stretch) or the
  /// wall force through the middle section (EndForceRootFind on the end force) matches the
  /// requested value; throws DivergenceError after max_matching_iterations corrections.
  void control_middle_section(Step& s) {
    if (!s.match_stretch && !s.match_force)
      return;
    double e_prev = std::numeric_limits<double>::quiet_NaN(), m_prev = e_prev;
    EndForceRootFind force_root;
    double last_err = 0.0, last_floor = 0.0;
    for (; s.n_match < options_.max_matching_iterations; ++s.n_match) {
      LoadStep next = s.applied;
      if (s.match_stretch) {
        const double m =
            measure_tube(*tregions_, scene_.particles.x, scene_.particles.thickness).lambda_z;
        const double err = m - s.load.axial_stretch;
        if (std::abs(err) <= options_.stretch_tolerance)
          return;
        const double e = s.applied.axial_stretch;
        double slope = (e - 1.0) / std::max(m - 1.0, 1e-12); // d(end)/d(middle)
        if (!(std::abs(s.load.axial_stretch - 1.0) > 1e-12) || !std::isfinite(slope))
          slope = 1.0;
        if (std::isfinite(e_prev) && std::abs(m - m_prev) > 1e-14)
          slope = (e - e_prev) / (m - m_prev);
        e_prev = e;
        m_prev = m;
        next.axial_stretch = e - slope * err;
      } else {
        const double t = section_axial_force(scene_, z_cut_);
        const double err = t - s.load.axial_force_mN;
        // The section force is known only to the equilibrium's residual through the section
        // (Newton's force tolerance); below that floor a correction cannot be measured (at
        // F = 0 the relative tolerance alone asks for ~1e-9 mN, below the ~2e-8 mN floor of a
        // carotid at 60 mmHg).
        const double floor = 2.0 * std::abs(section_residual(scene_, z_cut_));
        last_err = err;
        last_floor = floor;
        if (std::abs(err) <=
            std::max(options_.force_tolerance *
                         std::max(std::abs(s.load.axial_force_mN), force_tol_scale_),
                     floor))
          return;
        next.axial_force_mN = force_root.next(s.applied.axial_force_mN, err);
      }
      const LoadStepOutcome more =
          solve_load_step(scene_, *solver_, apply_, s.applied, next, static_cast<int>(s.k),
                          options_.max_cuts, verbose_);
      s.out.iterations += more.iterations;
      s.out.n_cuts += more.n_cuts;
      s.out.report = more.report;
      s.applied = next;
    }
    throw DivergenceError(
        "load step " + std::to_string(s.k) + " (" + describe(s.load) + "): the middle-section " +
            (s.match_stretch ? "stretch" : "axial force") +
            " did not reach the requested value in " + std::to_string(s.n_match) +
            " end-load corrections" +
            (s.match_force ? " (last difference " + std::to_string(last_err) +
                                 " mN, residual floor " + std::to_string(last_floor) + " mN)"
                           : std::string()),
        static_cast<int>(s.k));
  }

  /// With the default k_mf (FibreConfig::binding_slip_target > 0, Newton): while the converged
  /// step's largest binding distance exceeds the target fraction of the lattice edge, raises k_mf
  /// by 1.5 times the excess (the distance is T / k_mf for the force T a binding carries; at most
  /// 10x per raise and 1e4x the default in all) and solves the step again from its own state at
  /// the same loads. A solve that fails restores the last stiffness and state: the step keeps its
  /// slip, and the result its warning.
  void stiffen_binding(Step& s) {
    if (!binding_adapts())
      return;
    const double edge = config_.geometry.l0 / std::ldexp(1.0, config_.geometry.refinement);
    const double target = config_.fibres.binding_slip_target * edge;
    for (int raise = 0; raise < 8; ++raise) {
      const double slip = binding_->max_distance(scene_.particles.x);
      const double k0 = binding_->stiffness();
      const double k1 = std::min(k0 * std::min(10.0, 1.5 * slip / target), 1e4 * k_default_);
      if (slip <= target || !(k1 > k0))
        return;
      const Positions x_keep = scene_.particles.x;
      const int n_match = s.n_match;
      binding_->set_stiffness(k1);
      scene_.update_state();
      scene_.compute_forces();
      try {
        const LoadStepOutcome more =
            solve_load_step(scene_, *solver_, apply_, s.applied, s.applied, static_cast<int>(s.k),
                            options_.max_cuts, verbose_);
        s.out.iterations += more.iterations;
        s.out.n_cuts += more.n_cuts;
        s.out.report = more.report;
        s.n_match = 0;
        control_middle_section(s);
        s.n_match += n_match;
      } catch (const DivergenceError& e) {
        if (verbose_)
          std::cerr << "  load step " << s.k << ": k_mf " << k1 << " mN/mm did not converge ("
                    << e.what() << "); kept " << k0 << " mN/mm\n";
        binding_->set_stiffness(k0);
        s.n_match = n_match;
        restore_state(x_keep, s.applied);
        return;
      }
      ++run_.n_binding_raises;
      if (verbose_)
        std::cerr << "  load step " << s.k << ": binding distance " << slip << " mm > " << target
                  << " mm; k_mf " << k0 << " -> " << k1 << " mN/mm, step solved again\n";
    }
  }

  /// Puts the scene back into the state x under the loads `load` (positions, zero velocities,
  /// the terms' coefficients and forces), as a failed solve leaves it to be tried again.
  void restore_state(const Positions& x, const LoadStep& load) {
    Constraints c;
    c.resize(scene_.particles.size());
    scene_.particles.x = x;
    scene_.particles.v.setZero();
    apply_(scene_, load, load, c);
    scene_.update_state();
    scene_.compute_forces();
  }

  /// True where the run may raise the default binding (stiffen_binding).
  bool binding_adapts() const {
    return binding_ && config_.fibres.k_mf < 0.0 && config_.fibres.binding_slip_target > 0.0 &&
           solver_->name() == "newton";
  }

  /// solve(), and where it fails with a binding that adapts: the step again from its start with
  /// k_mf ten times higher (twice at most, within 1e4x the default). A soft binding lets the
  /// fibres slide far within a step that takes them to their stiff range, which can stop Newton
  /// before the step converges and the slip can be measured.
  void solve_or_stiffen(Step& s) {
    if (!binding_adapts()) {
      solve(s);
      return;
    }
    const Positions x_start = scene_.particles.x;
    for (int retry = 0;; ++retry) {
      try {
        solve(s);
        return;
      } catch (const DivergenceError& e) {
        const double k0 = binding_->stiffness(), k1 = 10.0 * k0;
        if (retry >= 2 || k1 > 1e4 * k_default_)
          throw;
        if (verbose_)
          std::cerr << "  load step " << s.k << ": failed (" << e.what() << "); k_mf " << k0
                    << " -> " << k1 << " mN/mm, step solved again from its start\n";
        binding_->set_stiffness(k1);
        ++run_.n_binding_raises;
        restore_state(x_start, previous_);
      }
    }
  }

  /// Keeps the converged state for the predictor, updates the end-load ratio / offset of the
  /// middle-section control, and appends the step's row (and VTK frame).
  void record(const Step& s) {
    previous2_ = previous_;
    previous_ = s.applied;
    x_last2_.swap(x_last_);
    x_last_ = scene_.particles.x;
    ++n_converged_;
    run_.iterations_per_step.push_back(s.out.iterations);
    run_.cuts_per_step.push_back(s.out.n_cuts);
    run_.matching_per_step.push_back(s.n_match);
    if (binding_)
      run_.max_binding_slip =
          std::max(run_.max_binding_slip, binding_->max_distance(scene_.particles.x));
    std::vector<double> row = tube_ ? tube_row(s) : sheet_row(s);
    row.push_back(s.out.iterations);
    row.push_back(s.out.report.residual);
    run_.table.add_row(row);
    if (vtk_)
      vtk_->write(scene_, row.front());
    if (verbose_) {
      std::cerr << "step " << s.k + 1 << "/" << config_.load_path.size() << " (" << describe(s.load)
                << "): " << s.out.iterations << " iterations, " << s.out.n_cuts
                << " cuts, residual " << s.out.report.residual << ";";
      for (std::size_t c = 1; c + 2 < row.size(); ++c)
        std::cerr << " " << run_.table.columns[c] << " " << row[c];
      std::cerr << "\n";
    }
  }

  std::vector<double> tube_row(const Step& s) {
    const TubeObservables o =
        measure_tube(*tregions_, scene_.particles.x, scene_.particles.thickness);
    if (s.prescribed && std::abs(o.lambda_z - 1.0) > 1e-9 &&
        std::abs(s.load.axial_stretch - 1.0) > 1e-9)
      stretch_ratio_ = (s.applied.axial_stretch - 1.0) / (o.lambda_z - 1.0);
    const double end_force =
        s.prescribed ? axial_reaction(*zmax_, scene_.particles.f) : s.applied.axial_force_mN;
    const double axial = section_axial_force(scene_, z_cut_);
    if (s.match_force)
      force_offset_ = s.applied.axial_force_mN - axial;
    const double pi = std::acos(-1.0);
    std::vector<double> row = {force_first_ ? s.load.axial_force_mN : s.load.pressure_kPa};
    if (force_first_)
      row.push_back(s.load.pressure_kPa);
    for (double v :
         {o.lambda_theta, o.lambda_z, o.outer_diameter, o.r_in, o.thickness, axial,
          axial - pi * o.r_in * o.r_in * s.load.pressure_kPa, end_force,
          s.prescribed ? s.applied.axial_stretch : std::numeric_limits<double>::quiet_NaN()})
      row.push_back(v);
    return row;
  }

  std::vector<double> sheet_row(const Step& s) const {
    const SheetObservables o =
        measure_sheet(*sregions_, scene_.mesh, scene_.particles.x, scene_.particles.thickness);
    return {s.load.edge_force_mN, o.lambda_x, o.lambda_y, o.thickness};
  }

  Scene& scene_;
  const RunOptions& options_;
  const SceneConfig& config_;
  const bool verbose_;
  const bool tube_;
  std::unique_ptr<EquilibriumSolver> solver_;
  const LoadApplier apply_;
  std::unique_ptr<VtkSeriesWriter> vtk_;
  DpdRun run_;
  bool force_first_ = false; // tube with only the axial force varying: F_mN is the first column
  std::unique_ptr<TubeRegions> tregions_;
  std::unique_ptr<SheetRegions> sregions_;
  const std::vector<int>* zmax_ = nullptr;
  bool has_edges_ = false;
  FibreMatrixBinding* binding_ = nullptr;
  double k_default_ = 0.0; // the binding stiffness the scene was built with
  double z_cut_ = 0.0;
  double force_tol_scale_ = 1.0;
  double stretch_ratio_ = 1.0; // end-to-end stretch / middle-third stretch of the last step
  double force_offset_ = 0.0;  // end-ring force - middle-section force of the last step
  LoadStep previous_;          // the loads applied at the ends in the last converged state
  LoadStep previous2_;         // ... and in the one before (predictor)
  Positions x_last_, x_last2_; // the last two converged states (predictor)
  int n_converged_ = 0;
};

} // namespace

void pin_rigid_modes(const Scene& scene, Constraints& c) {
  const WallMesh& m = scene.mesh;
  const Eigen::Index n = m.X0.cols();
  if (static_cast<Eigen::Index>(c.fixed.size()) != 3 * n)
    c.resize(n);
  if (!is_tube(scene)) {
    for (Eigen::Index i = 0; i < n; ++i)
      c.fix(static_cast<int>(i), 2);
    // centre particle: x, y; the matrix particle with the same X farthest in y: x.
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (Eigen::Index i = 0; i < n; ++i) {
      lo = lo.cwiseMin(m.X0.col(i).head<2>());
      hi = hi.cwiseMax(m.X0.col(i).head<2>());
    }
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    int c0 = -1;
    for (Eigen::Index i = 0; i < n; ++i)
      if (m.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix &&
          (c0 < 0 ||
           (m.X0.col(i).head<2>() - centre).norm() < (m.X0.col(c0).head<2>() - centre).norm()))
        c0 = static_cast<int>(i);
    int c1 = -1;
    const double tol = 1e-9 * (hi - lo).norm();
    for (Eigen::Index i = 0; i < n; ++i)
      if (m.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix && i != c0 &&
          std::abs(m.X0(0, i) - m.X0(0, c0)) <= tol &&
          (c1 < 0 || std::abs(m.X0(1, i) - m.X0(1, c0)) > std::abs(m.X0(1, c1) - m.X0(1, c0))))
        c1 = static_cast<int>(i);
    if (c1 < 0)
      throw std::runtime_error("pin_rigid_modes: no matrix particle above the sheet centre");
    c.fix(c0, 0);
    c.fix(c0, 1);
    c.fix(c1, 0);
    return;
  }
  const TubeRegions r = tube_regions(m);
  const auto& ring = r.rings[static_cast<std::size_t>(middle_ring(r))];
  int east = -1, west = -1, north = -1;
  auto angle = [&](int i) { return std::atan2(m.X0(1, i), m.X0(0, i)); };
  const double pi = std::acos(-1.0);
  for (int i : ring) {
    c.fix(i, 2);
    const double a = angle(i);
    if (east < 0 || std::abs(a) < std::abs(angle(east)))
      east = i;
    if (west < 0 || std::abs(std::abs(a) - pi) < std::abs(std::abs(angle(west)) - pi))
      west = i;
    if (north < 0 || std::abs(a - pi / 2) < std::abs(angle(north) - pi / 2))
      north = i;
  }
  c.fix(east, 1);
  c.fix(west, 1);
  c.fix(north, 0);
}

LoadApplier make_load_applier(const Scene& scene) {
  if (!is_tube(scene)) {
    EdgeForces* edges = dynamic_cast<EdgeForces*>(scene.find_term("edge_forces"));
    const auto shares = scene.config.edge_force_shares;
    return [edges, shares](Scene& s, const LoadStep& load, const LoadStep&, Constraints& c) {
      c.resize(s.particles.size());
      pin_rigid_modes(s, c);
      if (edges) {
        const double Fx = shares[0] * load.edge_force_mN, Fy = shares[1] * load.edge_force_mN;
        edges->set_total_force(0, Eigen::Vector3d(-Fx, 0, 0));
        edges->set_total_force(1, Eigen::Vector3d(Fx, 0, 0));
        edges->set_total_force(2, Eigen::Vector3d(0, -Fy, 0));
        edges->set_total_force(3, Eigen::Vector3d(0, Fy, 0));
      } else if (load.edge_force_mN != 0.0) {
        throw std::runtime_error("run: edge force requested but the scene has no edge_forces term");
      }
    };
  }
  auto regions = std::make_shared<TubeRegions>(tube_regions(scene.mesh));
  const double z_mid0 = regions->ring_z0[static_cast<std::size_t>(middle_ring(*regions))];
  auto* pressure = dynamic_cast<LuminalPressure*>(scene.find_term("luminal_pressure"));
  auto* edges = dynamic_cast<EdgeForces*>(scene.find_term("edge_forces"));
  const std::vector<int> zmin = group(scene, "z_min"), zmax = group(scene, "z_max");
  return [=](Scene& s, const LoadStep& load, const LoadStep&, Constraints& c) {
    c.resize(s.particles.size());
    pin_rigid_modes(s, c);
    if (pressure)
      pressure->set_pressure(load.pressure_kPa);
    else if (load.pressure_kPa != 0.0)
      throw std::runtime_error("run: pressure requested but the scene has no luminal_pressure");
    const bool prescribed = std::isfinite(load.axial_stretch);
    if (edges) {
      const double F = prescribed ? 0.0 : load.axial_force_mN;
      edges->set_total_force(0, Eigen::Vector3d(0, 0, -F));
      edges->set_total_force(1, Eigen::Vector3d(0, 0, F));
    } else if (!prescribed && load.axial_force_mN != 0.0) {
      throw std::runtime_error("run: axial force requested but the scene has no edge_forces term");
    }
    if (prescribed) {
      Positions& x = s.particles.x;
      const Positions& X0 = s.mesh.X0;
      // Current end-to-end stretch, then an affine initial guess for the free particles.
      double zt = 0, zb = 0, Zt = 0, Zb = 0;
      for (int i : zmax) {
        zt += x(2, i);
        Zt += X0(2, i);
      }
      for (int i : zmin) {
        zb += x(2, i);
        Zb += X0(2, i);
      }
      const double lam_now =
          (zt / zmax.size() - zb / zmin.size()) / (Zt / zmax.size() - Zb / zmin.size());
      const double ratio = load.axial_stretch / lam_now;
      if (std::abs(ratio - 1.0) > 1e-14)
        for (Eigen::Index i = 0; i < x.cols(); ++i)
          x(2, i) = z_mid0 + ratio * (x(2, i) - z_mid0);
      for (const auto* g : {&zmin, &zmax})
        for (int i : *g) {
          x(2, i) = z_mid0 + load.axial_stretch * (X0(2, i) - z_mid0);
          c.fix(i, 2);
        }
    }
  };
}

DpdRun run_quasi_static(const SceneConfig& config, const RunOptions& options) {
  Scene scene = build_scene(config);
  return run_quasi_static(scene, options);
}

DpdRun run_quasi_static(Scene& scene, const RunOptions& options) {
  DpdRun run;
  run_with_threads(scene.config.solver.n_threads,
                   [&] { run = QuasiStaticRun(scene, options).run(); });
  return run;
}

} // namespace mesowall::dpd
