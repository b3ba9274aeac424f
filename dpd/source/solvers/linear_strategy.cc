#include <mesowall/dpd/solvers/gmres.h>
#include <mesowall/dpd/solvers/linear_strategy.h>
#include <mesowall/dpd/solvers/sparse_direct.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace mesowall::dpd {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// The sparsity pattern of a compressed matrix (outer starts and inner indices). A symbolic
/// factorization may be reused only for a matrix with exactly this pattern: tension-only fibres
/// going slack and taut change the pattern without changing the number of non-zeros, and a
/// factorize() on a stale analysis writes out of bounds.
struct SparsityPattern {
  std::vector<int> outer, inner;
  template <class M>
  bool matches(const M& a) const {
    if (outer.size() != static_cast<std::size_t>(a.outerSize() + 1) ||
        inner.size() != static_cast<std::size_t>(a.nonZeros()))
      return false;
    return std::equal(outer.begin(), outer.end(), a.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), a.innerIndexPtr());
  }
  template <class M>
  void assign(const M& a) {
    outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
    inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  }
};

/// A direction is usable when finite and, unless the system allows an indefinite tangent, a
/// descent direction.
bool usable(const LinearSystem& s, const Eigen::VectorXd& dx) {
  return dx.allFinite() && (s.allow_indefinite || dx.dot(*s.rhs) > 0.0);
}

/// With the coefficient coupling, the direction from a factorization of the matrix alone is
/// refined by GMRES on the whole tangent (that factorization as preconditioner); if GMRES fails,
/// the frozen-coefficient direction is kept (the behaviour without the coupling).
template <class Factorization>
void refine(const LinearSystem& s, const Factorization& factorization, Eigen::VectorXd& dx,
            LinearStats& stats) {
  if (!s.coupled)
    return;
  Eigen::VectorXd d;
  int n_it = 0;
  if (gmres(s.apply_tangent, factorization, *s.rhs, d, s.tolerance, 30, 30, &n_it) &&
      (s.allow_indefinite || d.dot(*s.rhs) > 0.0))
    dx = d;
  stats.n_iterations += n_it;
}

/// Analyzes (if the pattern changed) and factorizes k with f; false if the factorization failed.
bool refactor(SparseFactorization& f, SparsityPattern& pattern, bool& analyzed, const SpMat& k) {
  if (!analyzed || !pattern.matches(k)) {
    f.analyze(k);
    analyzed = true;
    pattern.assign(k);
  }
  return f.factorize(k);
}

/// make_direct_linear_strategy()'s strategy.
class DirectLinearStrategy : public LinearStrategy {
 public:
  explicit DirectLinearStrategy(SolverConfig::LinearSolver kind)
      : kept_(make_sparse_factorization(kind)) {}
  std::string name() const override { return "direct"; }
  bool solve(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) override {
    return s.symmetric ? solve_symmetric(s, dx, stats) : solve_nonsymmetric(s, dx, stats);
  }

 private:
  bool solve_symmetric(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) {
    const SpMat& k = *s.matrix;
    if (!ldlt_pattern_.matches(k)) {
      ldlt_.analyzePattern(k);
      ldlt_pattern_.assign(k);
    }
    ldlt_.factorize(k);
    ++stats.n_factorizations;
    if (ldlt_.info() != Eigen::Success ||
        !(s.allow_indefinite ? ldlt_.vectorD().cwiseAbs().minCoeff() > 1e-14 * s.diag_scale
                             : ldlt_.vectorD().minCoeff() > 0.0))
      return false;
    dx = ldlt_.solve(*s.rhs);
    if (!usable(s, dx))
      return false;
    refine(s, ldlt_, dx, stats);
    return true;
  }

  /// GMRES on the current tangent preconditioned by `current_`; false if it did not converge or
  /// gave no usable direction. Marks the factorization stale when GMRES needed many iterations.
  bool gmres_with_current(const LinearSystem& s, int max_it, Eigen::VectorXd& dx,
                          LinearStats& stats) {
    int n_it = 0;
    const bool ok =
        gmres(s.apply_tangent, *current_, *s.rhs, dx, s.tolerance, max_it, max_it, &n_it) &&
        (s.allow_indefinite || dx.dot(*s.rhs) > 0.0);
    stats.n_iterations += n_it;
    if (n_it > 12)
      stale_ = true;
    return ok;
  }

  /// Makes f (of pattern `pattern`) the current factorization, factorized for the system.
  bool refresh(const LinearSystem& s, SparseFactorization& f, SparsityPattern& pattern,
               bool& analyzed, LinearStats& stats) {
    valid_ = refactor(f, pattern, analyzed, *s.matrix);
    ++stats.n_factorizations;
    current_ = &f;
    stale_ = false;
    dofs_ = *s.dof_of_free;
    return valid_;
  }

  /// Non-symmetric tangent (follower pressure): GMRES on the current tangent preconditioned by
  /// the last factorization; for an inexact kind a fresh one and GMRES again; else a fresh exact
  /// LU, whose solve is the step. Refactorizing every iteration or BiCGSTAB preconditioned by the
  /// LDLT of the symmetric part (which broke down at the first iteration of most load steps) cost
  /// 5-10x more on the table-1 tube (docs/dpd-quasi-static.md "Speed").
  bool solve_nonsymmetric(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) {
    if (valid_ && !stale_ && dofs_ == *s.dof_of_free && gmres_with_current(s, 20, dx, stats))
      return true;
    if (!kept_->exact() && refresh(s, *kept_, kept_pattern_, kept_analyzed_, stats) &&
        gmres_with_current(s, 40, dx, stats))
      return true;
    SparseFactorization* lu = kept_.get();
    SparsityPattern* pattern = &kept_pattern_;
    bool* analyzed = &kept_analyzed_;
    if (!lu->exact()) {
      if (!exact_lu_)
        exact_lu_ = make_sparse_factorization(SolverConfig::LinearSolver::umfpack);
      lu = exact_lu_.get();
      pattern = &exact_pattern_;
      analyzed = &exact_analyzed_;
    }
    if (!refresh(s, *lu, *pattern, *analyzed, stats))
      return false;
    dx = lu->solve(*s.rhs);
    if (!usable(s, dx))
      return false;
    refine(s, *lu, dx, stats);
    return true;
  }

  Eigen::SimplicialLDLT<SpMat> ldlt_;
  SparsityPattern ldlt_pattern_; // of the last analyzePattern (empty: none yet)
  /// The factorization of the strategy's kind; an inexact one (the symmetric part's Cholesky) is
  /// backed by an exact LU where GMRES fails with it.
  std::unique_ptr<SparseFactorization> kept_;
  std::unique_ptr<SparseFactorization> exact_lu_; // created on first need
  SparseFactorization* current_ = nullptr;        // the one GMRES is preconditioned with
  SparsityPattern kept_pattern_, exact_pattern_;  // of the last analyze() of each
  bool kept_analyzed_ = false, exact_analyzed_ = false;
  bool valid_ = false; // current_ is a successful factorization for the DOFs dofs_
  bool stale_ = false; // GMRES needed many iterations with it: refactor at the next use
  std::vector<int> dofs_;
};

} // namespace

std::unique_ptr<LinearStrategy> make_direct_linear_strategy(SolverConfig::LinearSolver kind) {
  return std::make_unique<DirectLinearStrategy>(kind);
}

} // namespace mesowall::dpd
