#include <mesowall/dpd/solvers/equilibrium.h>
#include <mesowall/dpd/solvers/sparse_direct.h>

#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <memory>
#include <iostream>
#include <sstream>

namespace mesowall::dpd {

namespace {

using terms::cross_matrix;
using terms::push_block;

/// The sparsity pattern of a compressed matrix (outer starts and inner indices). A symbolic
/// factorization may be reused only for a matrix with exactly this pattern: tension-only fibres
/// going slack and taut change the pattern without changing the number of non-zeros, and a
/// factorize() on a stale analysis writes out of bounds.
struct SparsityPattern {
  std::vector<int> outer, inner;
  template <class M> bool matches(const M& a) const {
    if (outer.size() != static_cast<std::size_t>(a.outerSize() + 1) ||
        inner.size() != static_cast<std::size_t>(a.nonZeros()))
      return false;
    return std::equal(outer.begin(), outer.end(), a.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), a.innerIndexPtr());
  }
  template <class M> void assign(const M& a) {
    outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
    inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  }
};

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

/// Full (non-symmetric) load stiffness K = -df/dx of the luminal pressure face forces
/// f_i = P g_t/6 N_t on each vertex of a triangle, N_t = (x2 - x1) x (x3 - x1):
/// df/dx1 = P g/6 [x3 - x2]x, df/dx2 = -P g/6 [x3 - x1]x, df/dx3 = P g/6 [x2 - x1]x, plus the
/// derivative of the thin-wall factor g_t = (r_t - h_t/2)/r_t = 1 - q_t, q_t = h0A0/(2 A_t r_t)
/// (h_t = h0 A0/A_t, r_t the centroid distance from the axis), which the term freezes within a
/// force evaluation: grad_b g = q (grad_b A / A + grad_b r / r), grad_b A = (x_{b+1} - x_{b+2}) x n
/// / 2, grad_b r = (c_x, c_y, 0) / (3 r). Without it Newton converges only linearly (rate ~0.5 on
/// the carotid tube, where h/(2 r) reaches 0.16). q_t is recovered from the frozen ratio at x.
void add_pressure_jacobian(const LuminalPressure& term, const WallMesh& mesh, const Positions& x,
                           Triplets& t) {
  const auto& tris = mesh.topology.triangles;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const auto& v = tris[k];
    const double c = term.pressure() * term.ratio(k) / 6.0;
    if (term.pressure() == 0.0)
      continue;
    const Eigen::Vector3d x1 = x.col(v[0]), x2 = x.col(v[1]), x3 = x.col(v[2]);
    const Eigen::Matrix3d d[3] = {c * cross_matrix(x3 - x2), -c * cross_matrix(x3 - x1),
                                  c * cross_matrix(x2 - x1)};
    // Derivative of the frozen factor.
    const Eigen::Vector3d N = (x2 - x1).cross(x3 - x1);
    const double two_a = N.norm();
    const Eigen::Vector3d cen = (x1 + x2 + x3) / 3.0;
    const double r = std::hypot(cen.x(), cen.y());
    const double q = 1.0 - term.ratio(k);
    Eigen::Vector3d grad_g[3];
    const bool with_g = q != 0.0 && two_a > 0.0 && r > 0.0;
    if (with_g) {
      const Eigen::Vector3d n = N / two_a;
      const double area = 0.5 * two_a;
      const Eigen::Vector3d grad_r(cen.x() / (3.0 * r), cen.y() / (3.0 * r), 0.0);
      const Eigen::Vector3d xs[3] = {x1, x2, x3};
      for (int b = 0; b < 3; ++b) {
        const Eigen::Vector3d grad_a = 0.5 * (xs[(b + 1) % 3] - xs[(b + 2) % 3]).cross(n);
        grad_g[b] = q * (grad_a / area + grad_r / r);
      }
    }
    const double p6 = term.pressure() / 6.0;
    for (int a = 0; a < 3; ++a)     // force on vertex a (the same for all three)
      for (int b = 0; b < 3; ++b) { // derivative with respect to vertex b
        Eigen::Matrix3d kblk = -d[b];
        if (with_g)
          kblk -= p6 * N * grad_g[b].transpose();
        push_block(t, v[a], v[b], kblk);
      }
  }
}

/// Restarted GMRES(restart) with right preconditioning for A x = b: A(v, out) sets out = A v,
/// M.solve(v) applies the preconditioner. Starts from x = M^-1 b. Returns true when the true
/// residual |b - A x| <= tol |b| within max_it iterations (n_it: the iterations taken).
template <class Op, class Preconditioner>
bool gmres(const Op& A, const Preconditioner& M, const Eigen::VectorXd& b, Eigen::VectorXd& x,
           double tol, int max_it, int restart, int* n_it) {
  const Eigen::Index n = b.size();
  const double bn = b.norm();
  *n_it = 0;
  if (bn == 0.0) {
    x.setZero(n);
    return true;
  }
  x = M.solve(b);
  if (!x.allFinite())
    return false;
  Eigen::MatrixXd V(n, restart + 1), H = Eigen::MatrixXd::Zero(restart + 1, restart);
  Eigen::VectorXd g(restart + 1), cs(restart), sn(restart), r(n), w(n);
  for (;;) {
    A(x, r);
    r = b - r;
    const double beta = r.norm();
    if (!std::isfinite(beta))
      return false;
    if (beta <= tol * bn)
      return true;
    if (*n_it >= max_it)
      return false;
    V.col(0) = r / beta;
    g.setZero();
    g(0) = beta;
    H.setZero();
    int k = 0;
    while (k < restart && *n_it < max_it) {
      A(M.solve(V.col(k)), w);
      for (int j = 0; j <= k; ++j) { // modified Gram-Schmidt
        H(j, k) = V.col(j).dot(w);
        w -= H(j, k) * V.col(j);
      }
      const double h_next = w.norm();
      if (!std::isfinite(h_next))
        return false;
      for (int j = 0; j < k; ++j) { // previous Givens rotations
        const double a = H(j, k), c = H(j + 1, k);
        H(j, k) = cs(j) * a + sn(j) * c;
        H(j + 1, k) = -sn(j) * a + cs(j) * c;
      }
      const double d = std::hypot(H(k, k), h_next);
      if (d == 0.0)
        return false;
      cs(k) = H(k, k) / d;
      sn(k) = h_next / d;
      H(k, k) = d;
      g(k + 1) = -sn(k) * g(k);
      g(k) = cs(k) * g(k);
      ++k;
      ++*n_it;
      if (h_next == 0.0 || std::abs(g(k)) <= tol * bn)
        break;
      V.col(k) = w / h_next;
    }
    const Eigen::VectorXd y =
        H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    x += M.solve(V.leftCols(k) * y);
    if (!x.allFinite())
      return false;
  }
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
/// solve); the luminal pressure's frozen factor is in add_pressure_jacobian() instead.
class CoefficientCoupling {
 public:
  CoefficientCoupling(Scene& scene, const std::vector<int>& dof_of_free, bool skip_pressure)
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
      if (n == 0 || (skip_pressure && dynamic_cast<const LuminalPressure*>(term.get())))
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

} // namespace

struct NewtonSolver::Factorization {
  explicit Factorization(SolverConfig::LinearSolver kind)
      : kept(make_sparse_factorization(kind)) {}
  /// The factorization of the options' kind; an inexact one (the symmetric part's Cholesky) is
  /// backed by an exact LU where GMRES fails with it.
  std::unique_ptr<SparseFactorization> kept;
  std::unique_ptr<SparseFactorization> exact_lu; // created on first need
  SparseFactorization* current = nullptr;       // the one GMRES is preconditioned with
  SparsityPattern pattern, exact_pattern;       // of the last analyze() of each
  bool kept_analyzed = false, exact_analyzed = false;
  bool valid = false;        // current is a successful factorization of dimension dof_of_free
  bool stale = false;        // GMRES needed many iterations with it: refactor at the next use
  std::vector<int> dof_of_free; // the free DOFs it was computed for
};

namespace {
/// Analyzes (if the pattern changed) and factorizes k with f; false if the factorization failed.
template <class M>
bool refactor(SparseFactorization& f, SparsityPattern& pattern, bool& analyzed, const M& k) {
  if (!analyzed || !pattern.matches(k)) {
    f.analyze(k);
    analyzed = true;
    pattern.assign(k);
  }
  return f.factorize(k);
}
} // namespace

SolveReport NewtonSolver::solve(Scene& scene, const Constraints& constraints) {
  using SpMat = Eigen::SparseMatrix<double>;
  if (!factorization_)
    factorization_ = std::make_shared<Factorization>(options_.linear_solver);
  Factorization& fac = *factorization_;
  SolveReport report;
  Particles& p = scene.particles;
  const Eigen::Index n = p.size();
  const int n_dof = static_cast<int>(3 * n);

  // Free-DOF numbering.
  std::vector<int> free_index(static_cast<std::size_t>(n_dof), -1);
  std::vector<int> dof_of_free;
  for (int k = 0; k < n_dof; ++k)
    if (!constraints.fixed[static_cast<std::size_t>(k)]) {
      free_index[static_cast<std::size_t>(k)] = static_cast<int>(dof_of_free.size());
      dof_of_free.push_back(k);
    }
  const int n_free = static_cast<int>(dof_of_free.size());

  scene.update_state();
  double energy = scene.compute_forces();
  Residual res = measure_residual(scene, constraints);
  const double initial = res.relative;
  auto fill = [&](int it) { report.record(it, res, energy); };
  fill(0);
  if (!res.finite || !std::isfinite(energy)) {
    report.failure = at_iteration(0, diagnose(scene, p.x, &constraints).str());
    return report;
  }
  if (const auto msg = first_check_failure(scene, p.x); !msg.empty()) {
    report.failure = at_iteration(0, "state outside the domain of term " + msg);
    return report;
  }

  CoefficientCoupling coupling(scene, dof_of_free, options_.full_pressure_jacobian);
  Triplets triplets;
  Triplets reduced;
  TripletAssembler assembler;
  SpMat K(n_free, n_free), Ks(n_free, n_free), shift(n_free, n_free);
  shift.setIdentity();
  Eigen::SimplicialLDLT<SpMat> ldlt;
  Eigen::VectorXd rhs(n_free), dx(n_free);
  Positions x0(3, n), ftrial(3, n), x_trial(3, n);
  double mu = 0.0; // Levenberg-Marquardt shift, kept between iterations and relaxed on success
  bool analyzed = false;
  bool force_shift = false; // the last exact Newton step failed its line search
  int n_retries = 0;
  int n_short = 0; // accepted steps shorter than 1/50 in a row (stagnation shift)
  SparsityPattern last_pattern;

  for (int it = 1; it <= options_.max_iterations; ++it) {
    if (res.relative <= options_.tolerance) {
      report.converged = true;
      return report;
    }
    // Hessian of the free DOFs.
    triplets.clear();
    bool symmetric = true;
    for (const auto& term : scene.terms) {
      if (const auto* lp = dynamic_cast<const LuminalPressure*>(term.get());
          lp && options_.full_pressure_jacobian) {
        add_pressure_jacobian(*lp, scene.mesh, p.x, triplets);
        symmetric = false;
      } else if (term->has_hessian()) {
        term->add_hessian(p.x, triplets);
      }
    }
    reduced.clear();
    reduced.reserve(triplets.size() + static_cast<std::size_t>(n_free));
    for (const auto& t : triplets) {
      const int r = free_index[static_cast<std::size_t>(t.row())];
      const int c = free_index[static_cast<std::size_t>(t.col())];
      if (r >= 0 && c >= 0)
        reduced.emplace_back(r, c, t.value());
    }
    for (int k = 0; k < n_free; ++k)
      reduced.emplace_back(k, k, 0.0);
    assembler.assemble(reduced, K);
    double diag_scale = 0.0;
    for (int k = 0; k < n_free; ++k)
      diag_scale = std::max(diag_scale, std::abs(K.coeff(k, k)));
    if (!(diag_scale > 0.0) || !std::isfinite(diag_scale))
      diag_scale = 1.0;
    for (int k = 0; k < n_free; ++k)
      rhs[k] = p.f.data()[dof_of_free[static_cast<std::size_t>(k)]];

    // Newton direction. First the unshifted tangent (the exact Newton step, which also converges
    // to equilibria that are saddles of the energy, e.g. the unwrinkled open tube whose matrix is
    // in axial compression); if that fails (singular, or its line search fails) the smallest
    // Levenberg-Marquardt shift that gives a positive definite matrix.
    bool factored = false;
    // Inexact Newton: the linear residual is a fraction of the force residual (forcing term
    // min(1e-4, 0.1 r), r the relative force residual), which keeps the convergence quadratic;
    // the stopping test is on the true force residual as before.
    const double linear_tolerance = std::clamp(0.1 * res.relative, 1e-12, 1e-4);
    bool plain = options_.allow_saddle && mu == 0.0 && !force_shift;
    for (int attempt = 0; attempt < 30; ++attempt) {
      Ks = mu > 0.0 ? SpMat(K + mu * shift) : K;
      // The full tangent: Ks plus the coefficient coupling (matrix-free).
      const auto apply_k = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
        out.noalias() = Ks * v;
        if (coupling.active())
          coupling.add(v, out);
      };
      // With the coupling, the direction from a factorization of Ks alone is refined by GMRES on
      // the full tangent (that factorization as preconditioner); if GMRES fails, the frozen-
      // coefficient direction is kept (the behaviour without the coupling).
      const auto refine = [&](const auto& factorization) {
        if (!coupling.active())
          return;
        Eigen::VectorXd d;
        int n_it = 0;
        if (gmres(apply_k, factorization, rhs, d, linear_tolerance, 30, 30, &n_it) &&
            (plain || d.dot(rhs) > 0.0))
          dx = d;
        report.n_linear_iterations += n_it;
      };
      if (!symmetric) {
        // Non-symmetric tangent (follower pressure): GMRES on the current tangent preconditioned
        // by the last sparse LU (kept across iterations and load steps, refreshed when GMRES
        // needs many iterations); if that fails, a fresh LU of the current tangent, whose solve
        // is the step. Refactorizing every iteration (SparseLU) or BiCGSTAB preconditioned by the
        // LDLT of the symmetric part (which broke down at the first iteration of most load steps)
        // cost 5-10x more on the table-1 tube (docs/dpd-quasi-static.md "Speed").
        Ks.makeCompressed();
        bool ok = false;
        if (fac.valid && !fac.stale && fac.dof_of_free == dof_of_free) {
          int n_it = 0;
          ok = gmres(apply_k, *fac.current, rhs, dx, linear_tolerance, 20, 20, &n_it) &&
               (plain || dx.dot(rhs) > 0.0);
          report.n_linear_iterations += n_it;
          if (n_it > 12)
            fac.stale = true;
        }
        if (!ok && !fac.kept->exact()) {
          // A fresh factorization of the symmetric part, then GMRES on the tangent with it.
          fac.valid = refactor(*fac.kept, fac.pattern, fac.kept_analyzed, Ks);
          ++report.n_factorizations;
          fac.current = fac.kept.get();
          fac.stale = false;
          fac.dof_of_free = dof_of_free;
          if (fac.valid) {
            int n_it = 0;
            ok = gmres(apply_k, *fac.current, rhs, dx, linear_tolerance, 40, 40, &n_it) &&
                 (plain || dx.dot(rhs) > 0.0);
            report.n_linear_iterations += n_it;
            if (n_it > 12)
              fac.stale = true;
          }
        }
        if (!ok) {
          // A fresh exact LU of the tangent, whose solve is the step.
          SparseFactorization* lu = fac.kept.get();
          SparsityPattern* pattern = &fac.pattern;
          bool* analyzed_lu = &fac.kept_analyzed;
          if (!lu->exact()) {
            if (!fac.exact_lu)
              fac.exact_lu = make_sparse_factorization(SolverConfig::LinearSolver::umfpack);
            lu = fac.exact_lu.get();
            pattern = &fac.exact_pattern;
            analyzed_lu = &fac.exact_analyzed;
          }
          fac.valid = refactor(*lu, *pattern, *analyzed_lu, Ks);
          ++report.n_factorizations;
          fac.current = lu;
          fac.stale = false;
          fac.dof_of_free = dof_of_free;
          if (fac.valid) {
            dx = lu->solve(rhs);
            ok = dx.allFinite() && (plain || dx.dot(rhs) > 0.0);
            if (ok)
              refine(*lu);
          }
        }
        if (ok) {
          factored = true;
          break;
        }
        plain = false;
        mu = mu > 0.0 ? 10.0 * mu : 1e-10 * diag_scale;
        continue;
      }
      Ks.makeCompressed();
      if (!analyzed || !last_pattern.matches(Ks)) {
        ldlt.analyzePattern(Ks);
        analyzed = true;
        last_pattern.assign(Ks);
      }
      ldlt.factorize(Ks);
      ++report.n_factorizations;
      if (ldlt.info() == Eigen::Success &&
          (plain ? ldlt.vectorD().cwiseAbs().minCoeff() > 1e-14 * diag_scale
                 : ldlt.vectorD().minCoeff() > 0.0)) {
        dx = ldlt.solve(rhs);
        if (dx.allFinite() && (plain || dx.dot(rhs) > 0.0)) {
          refine(ldlt);
          factored = true;
          break;
        }
      }
      plain = false;
      mu = mu > 0.0 ? 10.0 * mu : 1e-10 * diag_scale;
    }
    force_shift = false;
    if (!factored) {
      report.failure =
          at_iteration(it, "no positive definite shifted Hessian (mu = " + std::to_string(mu) +
                               "); " + diagnose(scene, p.x, &constraints).str());
      return report;
    }

    // Backtracking line search: Armijo on the energy at frozen coefficients (conservative scenes)
    // or a decrease of the force residual; with the coefficient coupling the residual of a trial
    // point is taken with its coefficients refreshed (the residual Newton is solving for).
    bool refreshed = false; // coefficients are those of a trial point, not of x0
    x0 = p.x;
    const double slope = dx.dot(rhs); // -dE/dalpha at alpha = 0
    const double r0 = free_norm(p.f, constraints);
    double alpha = 1.0;
    bool accepted = false;
    std::string last_reject;
    for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
      p.x = x0;
      for (int k = 0; k < n_free; ++k)
        p.x.data()[dof_of_free[static_cast<std::size_t>(k)]] += alpha * dx[k];
      const std::string bad = first_check_failure(scene, p.x);
      if (!bad.empty()) {
        last_reject = "check: " + bad;
        continue;
      }
      if (refreshed) { // back to the coefficients of x0 for the energy test
        std::swap(p.x, x_trial);
        p.x = x0;
        scene.update_state();
        std::swap(p.x, x_trial);
        refreshed = false;
      }
      const double e = scene.energy(p.x);
      if (!std::isfinite(e)) {
        last_reject = "non-finite energy";
        continue;
      }
      if (scene.conservative && slope > 0.0 && e <= energy - 1e-4 * alpha * slope) {
        accepted = true;
        break;
      }
      if (coupling.active()) {
        scene.update_state();
        refreshed = true;
      }
      ftrial.setZero();
      for (const auto& term : scene.terms)
        term->add_forces(p.x, ftrial);
      const double rt = free_norm(ftrial, constraints);
      if (std::isfinite(rt) && rt < (1.0 - 1e-4 * alpha) * r0) {
        accepted = true;
        break;
      }
      last_reject = "no decrease of energy or residual";
    }
    if (!accepted && refreshed) {
      p.x = x0;
      scene.update_state();
    }
    if (!accepted && plain) {
      // The exact Newton step did not reduce the residual: retry this iteration shifted.
      p.x = x0;
      force_shift = true;
      if (mu == 0.0)
        mu = 1e-10 * diag_scale;
      --it;
      if (++n_retries > options_.max_iterations)
        break;
      continue;
    }
    if (!accepted) {
      p.x = x0;
      report.failure = at_iteration(it, "line search failed (" + last_reject + "); " +
                                            diagnose(scene, p.x, &constraints).str());
      return report;
    }
    if (alpha == 1.0)
      mu *= 0.1;
    // Stagnation shift (EquilibriumOptions::stagnation_steps): short steps in a row mean the
    // (exact or lightly shifted) Newton direction is poor; a larger shift turns it toward the
    // steepest descent of the residual.
    if (alpha < 0.02) {
      if (options_.stagnation_steps > 0 && ++n_short >= options_.stagnation_steps) {
        mu = std::max(10.0 * mu, 1e-8 * diag_scale);
        n_short = 0;
      }
    } else {
      n_short = 0;
    }
    if (mu < 1e-14 * diag_scale)
      mu = 0.0;

    scene.update_state();
    energy = scene.compute_forces();
    res = measure_residual(scene, constraints);
    fill(it);
    if (options_.verbose)
      std::cerr << "  newton " << it << ": residual " << res.relative << " (max |f| "
                << res.max_free_force << " mN at particle " << res.worst_particle << "), step "
                << alpha << ", shift " << mu << "\n";
    if (!res.finite || !std::isfinite(energy)) {
      report.failure = at_iteration(it, diagnose(scene, p.x, &constraints).str());
      return report;
    }
    if (res.relative > 1e6 * std::max(initial, options_.tolerance)) {
      report.failure = at_iteration(it, "residual grew to " + std::to_string(res.relative) + "; " +
                                            diagnose(scene, p.x, &constraints).str());
      return report;
    }
  }
  if (res.relative <= options_.tolerance) {
    report.converged = true;
    return report;
  }
  report.failure = at_iteration(report.iterations,
                                "not converged (residual " + std::to_string(res.relative) +
                                    " > tolerance); " + diagnose(scene, p.x, &constraints).str());
  return report;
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
