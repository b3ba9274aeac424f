#include <mesowall/dpd/solvers/equilibrium.h>

#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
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

/// Right-preconditioned BiCGSTAB for A x = b with the factorized preconditioner M (an LDLT of
/// the symmetric part of A). Returns true when |b - A x| <= tol |b| within max_it iterations.
template <class Matrix, class Preconditioner>
bool bicgstab(const Matrix& A, const Preconditioner& M, const Eigen::VectorXd& b,
              Eigen::VectorXd& x, double tol, int max_it, int* n_it) {
  const double bn = b.norm();
  x = M.solve(b);
  if (bn == 0.0 || !x.allFinite())
    return bn == 0.0;
  Eigen::VectorXd r = b - A * x;
  const Eigen::VectorXd r0 = r;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(b.size()), v = p, y, z, sv, t;
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  for (int i = 0; i < max_it; ++i) {
    if (n_it)
      *n_it = i;
    if (r.norm() <= tol * bn)
      return true;
    const double rho_new = r0.dot(r);
    if (rho_new == 0.0 || omega == 0.0)
      return false;
    const double beta = (rho_new / rho) * (alpha / omega);
    p = r + beta * (p - omega * v);
    y = M.solve(p);
    v = A * y;
    const double r0v = r0.dot(v);
    if (r0v == 0.0)
      return false;
    alpha = rho_new / r0v;
    sv = r - alpha * v;
    if (sv.norm() <= tol * bn) {
      x += alpha * y;
      return x.allFinite();
    }
    z = M.solve(sv);
    t = A * z;
    const double tt = t.squaredNorm();
    if (tt == 0.0)
      return false;
    omega = t.dot(sv) / tt;
    x += alpha * y + omega * z;
    r = sv - omega * t;
    rho = rho_new;
    if (!x.allFinite())
      return false;
  }
  return r.norm() <= tol * bn;
}

} // namespace

SolveReport NewtonSolver::solve(Scene& scene, const Constraints& constraints) {
  using SpMat = Eigen::SparseMatrix<double>;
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
  auto fill = [&](int it) {
    report.iterations = it;
    report.residual = res.relative;
    report.max_force = res.max_free_force;
    report.load_scale = res.load_scale;
    report.energy = energy;
  };
  fill(0);
  if (!res.finite || !std::isfinite(energy)) {
    report.failure = at_iteration(0, diagnose(scene, p.x, &constraints).str());
    return report;
  }
  if (const auto msg = first_check_failure(scene, p.x); !msg.empty()) {
    report.failure = at_iteration(0, "state outside the domain of term " + msg);
    return report;
  }

  Triplets triplets;
  Triplets reduced;
  SpMat K(n_free, n_free), Ks(n_free, n_free), shift(n_free, n_free);
  shift.setIdentity();
  Eigen::SimplicialLDLT<SpMat> ldlt, ldlt_pre;
  SpMat Sym;
  bool sym_analyzed = false;
  SparsityPattern last_sym_pattern;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
  Eigen::VectorXd rhs(n_free), dx(n_free);
  Positions x0(3, n), ftrial(3, n);
  double mu = 0.0; // Levenberg-Marquardt shift, kept between iterations and relaxed on success
  bool analyzed = false, lu_analyzed = false;
  bool force_shift = false; // the last exact Newton step failed its line search
  int n_retries = 0;
  SparsityPattern last_pattern, last_lu_pattern;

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
    K.setFromTriplets(reduced.begin(), reduced.end());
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
    bool plain = options_.allow_saddle && mu == 0.0 && !force_shift;
    for (int attempt = 0; attempt < 30; ++attempt) {
      Ks = mu > 0.0 ? SpMat(K + mu * shift) : K;
      if (!symmetric) {
        // Fast path: BiCGSTAB on the full tangent, preconditioned by the LDLT of its symmetric
        // part (a few times cheaper than SparseLU on a tube, whose periodic seam fills the LU).
        {
          Sym = SpMat(0.5 * (Ks + SpMat(Ks.transpose())));
          Sym.makeCompressed();
          if (!sym_analyzed || !last_sym_pattern.matches(Sym)) {
            ldlt_pre.analyzePattern(Sym);
            sym_analyzed = true;
            last_sym_pattern.assign(Sym);
          }
          ldlt_pre.factorize(Sym);
          ++report.n_factorizations;
          int n_it = 0;
          if (ldlt_pre.info() == Eigen::Success &&
              ldlt_pre.vectorD().cwiseAbs().minCoeff() > 1e-14 * diag_scale &&
              bicgstab(Ks, ldlt_pre, rhs, dx, 1e-11, 100, &n_it) && dx.allFinite() &&
              (plain || dx.dot(rhs) > 0.0)) {
            factored = true;
            break;
          }
        }
        Ks.makeCompressed();
        if (!lu_analyzed || !last_lu_pattern.matches(Ks)) {
          lu.analyzePattern(Ks);
          lu_analyzed = true;
          last_lu_pattern.assign(Ks);
        }
        lu.factorize(Ks);
        ++report.n_factorizations;
        if (lu.info() == Eigen::Success) {
          dx = lu.solve(rhs);
          if (dx.allFinite() && (plain || dx.dot(rhs) > 0.0)) {
            factored = true;
            break;
          }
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

    // Backtracking line search with frozen coefficients.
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
      const double e = scene.energy(p.x);
      if (!std::isfinite(e)) {
        last_reject = "non-finite energy";
        continue;
      }
      if (scene.conservative && slope > 0.0 && e <= energy - 1e-4 * alpha * slope) {
        accepted = true;
        break;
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
