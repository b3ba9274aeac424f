#include <mesowall/dpd/solvers/equilibrium.h>
#include <mesowall/dpd/solvers/linear_strategy.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

namespace mesowall::dpd {

namespace {

/// Force-residual 2-norm over the free DOFs of f.
double free_norm(const Positions& f, const Constraints& c) {
  double s = 0.0;
  const double* p = f.data();
  for (std::size_t k = 0; k < c.fixed.size(); ++k)
    if (!c.fixed[k])
      s += p[k] * p[k];
  return std::sqrt(s);
}

std::string at_iteration(int it, const std::string& what) {
  std::ostringstream s;
  s << "iteration " << it << ": " << what;
  return s.str();
}

/// Assembles triplets into a compressed matrix. When the (row, col) sequence is the one of the
/// previous call (the usual case: it changes only when a tension-only fibre goes slack or taut),
/// the values are scattered into the existing storage through a map instead of
/// setFromTriplets(), which re-sorts ~1e5 triplets (1.6 ms per Newton iteration on the table-1
/// tube). Duplicates are summed in triplet order either way, so the matrix is the same.
class TripletAssembler {
 public:
  void assemble(const Triplets& t, Eigen::SparseMatrix<double>& K) {
    bool same = t.size() == rows_.size() && K.isCompressed();
    for (std::size_t i = 0; same && i < t.size(); ++i)
      same = t[i].row() == rows_[i] && t[i].col() == cols_[i];
    if (same) {
      double* v = K.valuePtr();
      std::fill(v, v + K.nonZeros(), 0.0);
      for (std::size_t i = 0; i < t.size(); ++i)
        v[slot_[i]] += t[i].value();
      return;
    }
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
    rows_.resize(t.size());
    cols_.resize(t.size());
    slot_.resize(t.size());
    const int* outer = K.outerIndexPtr();
    const int* inner = K.innerIndexPtr();
    for (std::size_t i = 0; i < t.size(); ++i) {
      rows_[i] = t[i].row();
      cols_[i] = t[i].col();
      const int* b = inner + outer[cols_[i]];
      const int* e = inner + outer[cols_[i] + 1];
      slot_[i] = static_cast<int>(std::lower_bound(b, e, rows_[i]) - inner);
    }
  }

 private:
  std::vector<int> rows_, cols_, slot_;
};

/// The part of the tangent that comes from the state-dependent coefficients (WLC kBT/p from the
/// particle thickness, the area constraint's h_t, ...: ForceTerm::update_coefficients). Newton's
/// equilibrium is R(x) = F(x; c(x)) = 0 (coefficients refreshed at every iterate); the terms'
/// Hessians are those of F at frozen c, so without this part Newton converges only linearly
/// (about 17 iterations per load step on the wlc_pow tube). Applied matrix-free as
/// Kc v = -(F(x; c(x + e v)) - F(x; c(x - e v))) / (2 e) (central difference; the forces are
/// linear in the coefficients, so the error is O(e^2) in c'''). Only the terms whose forces
/// change when their coefficients are refreshed at a perturbed state take part (found once per
/// solve); a term with a full tangent (ForceTerm::add_full_tangent, the luminal pressure)
/// has the derivative of its frozen coefficients in it instead.
class CoefficientCoupling {
 public:
  CoefficientCoupling(Scene& scene, const std::vector<int>& dof_of_free, bool skip_full_tangents)
      : scene_(scene)
      , dof_of_free_(dof_of_free)
      , tmp_(scene.particles) {
    const Positions& x = scene.particles.x;
    const Eigen::Index n = x.cols();
    scale_ = 1.0;
    if (n > 0)
      scale_ = std::max(1e-300, (x.colwise() - x.rowwise().mean()).cwiseAbs().maxCoeff());
    // Probe: refresh every term's coefficients at a perturbed state, compare its forces at x.
    Positions dxp(3, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        dxp(c, i) = 1e-3 * scale_ * std::sin(0.7 * static_cast<double>(3 * i + c) + 0.3);
    set_state(dxp, 1.0);
    Positions f0(3, n), f1(3, n);
    for (const auto& term : scene.terms) {
      if (n == 0 || (skip_full_tangents && term->has_full_tangent()))
        continue;
      f0.setZero();
      term->add_forces(x, f0);
      term->update_coefficients(tmp_);
      f1.setZero();
      term->add_forces(x, f1);
      term->update_coefficients(scene.particles);
      if ((f1 - f0).cwiseAbs().maxCoeff() > 0.0)
        terms_.push_back(term.get());
    }
    f_plus_.resize(3, n);
    f_minus_.resize(3, n);
    dir_.resize(3, n);
  }

  bool active() const { return !terms_.empty(); }

  /// out += Kc v (v, out over the free DOFs).
  void add(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    const double vmax = v.cwiseAbs().maxCoeff();
    if (!(vmax > 0.0))
      return;
    const double e = 1e-6 * scale_ / vmax;
    dir_.setZero();
    for (std::size_t k = 0; k < dof_of_free_.size(); ++k)
      dir_.data()[dof_of_free_[k]] = v[static_cast<Eigen::Index>(k)];
    forces_at(dir_, e, f_plus_);
    forces_at(dir_, -e, f_minus_);
    for (Term* t : terms_)
      t->update_coefficients(scene_.particles);
    const double c = -0.5 / e;
    for (std::size_t k = 0; k < dof_of_free_.size(); ++k) {
      const int d = dof_of_free_[k];
      out[static_cast<Eigen::Index>(k)] += c * (f_plus_.data()[d] - f_minus_.data()[d]);
    }
  }

 private:
  using Term = ForceTerm;
  void set_state(const Positions& dir, double e) {
    tmp_.x = scene_.particles.x + e * dir;
    if (scene_.thickness_model)
      scene_.thickness_model(tmp_.x, tmp_.thickness, tri_h_);
    else
      tmp_.thickness = scene_.particles.thickness;
  }
  void forces_at(const Positions& dir, double e, Positions& f) {
    set_state(dir, e);
    f.setZero();
    for (Term* t : terms_) {
      t->update_coefficients(tmp_);
      t->add_forces(scene_.particles.x, f);
    }
  }

  Scene& scene_;
  const std::vector<int>& dof_of_free_;
  Particles tmp_;
  Eigen::VectorXd tri_h_;
  double scale_ = 1.0;
  std::vector<Term*> terms_;
  Positions f_plus_, f_minus_, dir_;
};

/// The outcome of a line search: the accepted step length, or why the last trial was refused.
struct LineSearch {
  bool accepted = false;
  double alpha = 1.0;
  std::string last_reject;
};

/// One Newton solve: the free-DOF numbering, the current state (energy, residual), the assembled
/// tangent, the Levenberg-Marquardt shift and the steps of an iteration as members, in the order
/// NewtonSolver::solve calls them.
class NewtonSteps {
 public:
  NewtonSteps(Scene& scene, const Constraints& constraints, const EquilibriumOptions& options,
              LinearStrategy& linear, SolveReport& report)
      : scene_(scene)
      , p_(scene.particles)
      , constraints_(constraints)
      , options_(options)
      , linear_(linear)
      , report_(report) {
    number_free_dofs();
  }

  /// Refreshes the coefficients, evaluates forces, energy and residual at the current positions
  /// and records them as iteration `it`. False (report.failure set) on a non-finite state.
  bool evaluate(int it) {
    scene_.update_state();
    energy_ = scene_.compute_forces();
    res_ = measure_residual(scene_, constraints_);
    report_.record(it, res_, energy_);
    if (it > 0 && options_.verbose)
      std::cerr << "  newton " << it << ": residual " << res_.relative << " (max |f| "
                << res_.max_free_force << " mN at particle " << res_.worst_particle << "), step "
                << alpha_ << ", shift " << mu_ << "\n";
    if (!res_.finite || !std::isfinite(energy_))
      return fail(it, diagnose(scene_, p_.x, &constraints_).str());
    return true;
  }

  /// The initial state: evaluated, inside every term's domain; then the coefficient coupling and
  /// the work arrays. False (report.failure set) if the solve cannot start.
  bool start() {
    if (!evaluate(0))
      return false;
    initial_ = res_.relative;
    if (const auto msg = first_check_failure(scene_, p_.x); !msg.empty())
      return fail(0, "state outside the domain of term " + msg);
    coupling_ = std::make_unique<CoefficientCoupling>(scene_, dof_of_free_,
                                                      options_.full_load_tangents);
    const Eigen::Index n = p_.size();
    k_.resize(n_free_, n_free_);
    ks_.resize(n_free_, n_free_);
    shift_.resize(n_free_, n_free_);
    shift_.setIdentity();
    rhs_.resize(n_free_);
    dx_.resize(n_free_);
    x0_.resize(3, n);
    ftrial_.resize(3, n);
    x_trial_.resize(3, n);
    return true;
  }

  bool converged() const { return res_.relative <= options_.tolerance; }

  /// K: every term's tangent over the free DOFs (its full tangent where it has one and the
  /// options ask for it, else its Hessian), with an explicit zero diagonal; the right-hand side
  /// (the free forces) and the scale of the diagonal.
  void assemble_tangent() {
    symmetric_ = scene_.hessian(p_.x, options_.full_load_tangents, triplets_);
    reduced_.clear();
    reduced_.reserve(triplets_.size() + static_cast<std::size_t>(n_free_));
    for (const auto& t : triplets_) {
      const int r = free_index_[static_cast<std::size_t>(t.row())];
      const int c = free_index_[static_cast<std::size_t>(t.col())];
      if (r >= 0 && c >= 0)
        reduced_.emplace_back(r, c, t.value());
    }
    for (int k = 0; k < n_free_; ++k)
      reduced_.emplace_back(k, k, 0.0);
    assembler_.assemble(reduced_, k_);
    diag_scale_ = 0.0;
    for (int k = 0; k < n_free_; ++k)
      diag_scale_ = std::max(diag_scale_, std::abs(k_.coeff(k, k)));
    if (!(diag_scale_ > 0.0) || !std::isfinite(diag_scale_))
      diag_scale_ = 1.0;
    for (int k = 0; k < n_free_; ++k)
      rhs_[k] = p_.f.data()[dof_of_free_[static_cast<std::size_t>(k)]];
  }

  /// The Newton direction. First the unshifted tangent (the exact Newton step, which also
  /// converges to equilibria that are saddles of the energy, e.g. the unwrinkled open tube whose
  /// matrix is in axial compression); if the linear strategy cannot solve it (or its line search
  /// failed), the smallest Levenberg-Marquardt shift mu I, raised tenfold from 1e-10 of the
  /// diagonal, with which it finds a descent direction. Inexact Newton: the linear residual is a
  /// fraction of the force residual (forcing term min(1e-4, 0.1 r)), which keeps the convergence
  /// quadratic. False: no shift in 30 tries worked.
  bool find_direction() {
    LinearSystem system;
    system.matrix = &ks_;
    system.rhs = &rhs_;
    system.coupled = coupling_->active();
    system.symmetric = symmetric_;
    system.diag_scale = diag_scale_;
    system.tolerance = std::clamp(0.1 * res_.relative, 1e-12, 1e-4);
    system.dof_of_free = &dof_of_free_;
    system.apply_tangent = [this](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
      out.noalias() = ks_ * v;
      if (coupling_->active())
        coupling_->add(v, out);
    };
    plain_ = options_.allow_saddle && mu_ == 0.0 && !force_shift_;
    force_shift_ = false;
    LinearStats stats;
    bool found = false;
    for (int attempt = 0; attempt < 30 && !found; ++attempt) {
      ks_ = mu_ > 0.0 ? SpMat(k_ + mu_ * shift_) : k_;
      ks_.makeCompressed();
      system.allow_indefinite = plain_;
      found = linear_.solve(system, dx_, stats);
      if (!found) {
        plain_ = false;
        raise_shift();
      }
    }
    report_.n_factorizations += stats.n_factorizations;
    report_.n_linear_iterations += stats.n_iterations;
    return found;
  }

  /// Backtracking line search along dx: Armijo on the energy at frozen coefficients (conservative
  /// scenes) or a decrease of the force residual; with the coefficient coupling the residual of a
  /// trial point is taken with its coefficients refreshed (the residual Newton is solving for).
  /// A trial must pass every term's check() and have a finite energy. Refused: the positions
  /// (and coefficients) of the start.
  LineSearch line_search() {
    LineSearch ls;
    bool refreshed = false; // coefficients are those of a trial point, not of x0
    x0_ = p_.x;
    const double slope = dx_.dot(rhs_); // -dE/dalpha at alpha = 0
    const double r0 = free_norm(p_.f, constraints_);
    for (int k = 0; k < 40; ++k, ls.alpha *= 0.5) {
      set_trial(ls.alpha);
      const std::string bad = first_check_failure(scene_, p_.x);
      if (!bad.empty()) {
        ls.last_reject = "check: " + bad;
        continue;
      }
      if (refreshed) { // back to the coefficients of x0 for the energy test
        std::swap(p_.x, x_trial_);
        p_.x = x0_;
        scene_.update_state();
        std::swap(p_.x, x_trial_);
        refreshed = false;
      }
      const double e = scene_.energy(p_.x);
      if (!std::isfinite(e)) {
        ls.last_reject = "non-finite energy";
        continue;
      }
      if (scene_.conservative && slope > 0.0 && e <= energy_ - 1e-4 * ls.alpha * slope) {
        ls.accepted = true;
        return ls;
      }
      if (coupling_->active()) {
        scene_.update_state();
        refreshed = true;
      }
      if (trial_residual() < (1.0 - 1e-4 * ls.alpha) * r0) {
        ls.accepted = true;
        return ls;
      }
      ls.last_reject = "no decrease of energy or residual";
    }
    p_.x = x0_;
    if (refreshed)
      scene_.update_state();
    return ls;
  }

  /// True when the refused step was the exact Newton step (then the iteration is retried
  /// shifted).
  bool step_was_exact() const { return plain_; }

  /// Makes the next find_direction() start from a shifted tangent.
  void retry_shifted() {
    force_shift_ = true;
    if (mu_ == 0.0)
      mu_ = 1e-10 * diag_scale_;
  }

  /// After an accepted step of length alpha: a full step relaxes the shift tenfold; short steps
  /// in a row (EquilibriumOptions::stagnation_steps) mean the (exact or lightly shifted) Newton
  /// direction is poor, and a larger shift turns it toward the steepest descent of the residual.
  /// A negligible shift becomes zero (the exact step again).
  void update_shift(double alpha) {
    alpha_ = alpha;
    if (alpha == 1.0)
      mu_ *= 0.1;
    if (alpha < 0.02) {
      if (options_.stagnation_steps > 0 && ++n_short_ >= options_.stagnation_steps) {
        mu_ = std::max(10.0 * mu_, 1e-8 * diag_scale_);
        n_short_ = 0;
      }
    } else {
      n_short_ = 0;
    }
    if (mu_ < 1e-14 * diag_scale_)
      mu_ = 0.0;
  }

  /// True (report.failure set) when the residual grew beyond any hope (1e6 times the initial).
  bool diverged(int it) {
    if (res_.relative <= 1e6 * std::max(initial_, options_.tolerance))
      return false;
    fail(it, "residual grew to " + std::to_string(res_.relative) + "; " + diagnosis());
    return true;
  }

  /// Sets report.failure to "iteration it: what"; returns false.
  bool fail(int it, const std::string& what) {
    report_.failure = at_iteration(it, what);
    return false;
  }

  double shift() const { return mu_; }
  double residual() const { return res_.relative; }
  /// diagnose() of the current state, in one line.
  std::string diagnosis() const { return diagnose(scene_, p_.x, &constraints_).str(); }

 private:
  using SpMat = Eigen::SparseMatrix<double>;

  void number_free_dofs() {
    const int n_dof = static_cast<int>(3 * p_.size());
    free_index_.assign(static_cast<std::size_t>(n_dof), -1);
    for (int k = 0; k < n_dof; ++k)
      if (!constraints_.fixed[static_cast<std::size_t>(k)]) {
        free_index_[static_cast<std::size_t>(k)] = static_cast<int>(dof_of_free_.size());
        dof_of_free_.push_back(k);
      }
    n_free_ = static_cast<int>(dof_of_free_.size());
  }

  void raise_shift() { mu_ = mu_ > 0.0 ? 10.0 * mu_ : 1e-10 * diag_scale_; }

  /// positions x0 + alpha dx.
  void set_trial(double alpha) {
    p_.x = x0_;
    for (int k = 0; k < n_free_; ++k)
      p_.x.data()[dof_of_free_[static_cast<std::size_t>(k)]] += alpha * dx_[k];
  }

  /// Free-force norm at the trial positions (infinity if not finite).
  double trial_residual() {
    scene_.forces(p_.x, ftrial_);
    const double rt = free_norm(ftrial_, constraints_);
    return std::isfinite(rt) ? rt : std::numeric_limits<double>::infinity();
  }

  Scene& scene_;
  Particles& p_;
  const Constraints& constraints_;
  const EquilibriumOptions& options_;
  LinearStrategy& linear_;
  SolveReport& report_;

  std::vector<int> free_index_, dof_of_free_;
  int n_free_ = 0;
  double energy_ = 0.0;
  Residual res_;
  double initial_ = 0.0;
  std::unique_ptr<CoefficientCoupling> coupling_;
  Triplets triplets_, reduced_;
  TripletAssembler assembler_;
  SpMat k_, ks_, shift_;
  double diag_scale_ = 1.0;
  Eigen::VectorXd rhs_, dx_;
  Positions x0_, ftrial_, x_trial_;
  bool symmetric_ = true;
  double mu_ = 0.0;          // Levenberg-Marquardt shift, kept between iterations
  double alpha_ = 1.0;       // the last accepted step length
  bool plain_ = false;       // the direction is the exact (unshifted) Newton step
  bool force_shift_ = false; // the last exact Newton step failed its line search
  int n_short_ = 0;          // accepted steps shorter than 1/50 in a row
};

} // namespace

SolveReport NewtonSolver::solve(Scene& scene, const Constraints& constraints) {
  if (!linear_)
    linear_ = make_direct_linear_strategy(options_.linear_solver);
  SolveReport report;
  NewtonSteps newton(scene, constraints, options_, *linear_, report);
  if (!newton.start())
    return report;
  int n_retries = 0;
  for (int it = 1; it <= options_.max_iterations; ++it) {
    if (newton.converged()) {
      report.converged = true;
      return report;
    }
    newton.assemble_tangent();
    if (!newton.find_direction()) {
      newton.fail(it, "no positive definite shifted Hessian (mu = " +
                          std::to_string(newton.shift()) + "); " + newton.diagnosis());
      return report;
    }
    const LineSearch ls = newton.line_search();
    if (!ls.accepted && newton.step_was_exact()) {
      // The exact Newton step did not reduce the residual: retry this iteration shifted.
      newton.retry_shifted();
      --it;
      if (++n_retries > options_.max_iterations)
        break;
      continue;
    }
    if (!ls.accepted) {
      newton.fail(it, "line search failed (" + ls.last_reject + "); " + newton.diagnosis());
      return report;
    }
    newton.update_shift(ls.alpha);
    if (!newton.evaluate(it) || newton.diverged(it))
      return report;
  }
  if (newton.converged()) {
    report.converged = true;
    return report;
  }
  newton.fail(report.iterations, "not converged (residual " + std::to_string(newton.residual()) +
                                     " > tolerance); " + newton.diagnosis());
  return report;
}

void NewtonSolver::set_linear_strategy(std::shared_ptr<LinearStrategy> strategy) {
  linear_ = std::move(strategy);
}

std::unique_ptr<EquilibriumSolver> make_equilibrium_solver(const SolverConfig& config) {
  EquilibriumOptions o;
  o.tolerance = config.force_tolerance;
  o.verbose = config.verbose;
  o.stagnation_steps = config.stagnation_steps;
  o.linear_solver = config.linear_solver;
  switch (config.method) {
  case SolverConfig::Method::newton:
    o.max_iterations = std::min(config.max_iterations, 200);
    return std::make_unique<NewtonSolver>(o);
  case SolverConfig::Method::fire:
    o.max_iterations = config.max_iterations;
    return std::make_unique<FireSolver>(o);
  default:
    throw std::runtime_error(
        "make_equilibrium_solver: method 'verlet' is dynamics, not a quasi-static solver");
  }
}

} // namespace mesowall::dpd
