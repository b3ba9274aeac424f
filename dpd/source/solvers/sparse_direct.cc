#include <mesowall/dpd/solvers/sparse_direct.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>

#include <cholmod.h>
#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <stdexcept>
#include <string>

namespace mesowall::dpd {

struct SparseDirectLU::Impl {
  // Eigen's SparseLU (COLAMD column ordering, supernodal panels).
  Eigen::SparseLU<Matrix, Eigen::COLAMDOrdering<int>> eigen_lu;
  bool eigen_valid = false;

  // UMFPACK: the symbolic object of the last analyze(), the numeric one of the last successful
  // factorize(), and the control settings.
  void* symbolic = nullptr;
  void* numeric = nullptr;
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
  int n = 0;

  Impl() {
    umfpack_di_defaults(control);
    // Nested dissection (METIS on A + A^T under UMFPACK's symmetric strategy, which the tangent's
    // symmetric pattern selects): the fill of a surface mesh grows as N log N instead of the
    // N^1.3-N^1.5 of a minimum-degree or COLAMD ordering.
    control[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS;
    // No iterative refinement: solve() must not read the matrix (it may have changed), and the
    // factorization is used as GMRES's preconditioner, whose outer iteration refines anyway.
    control[UMFPACK_IRSTEP] = 0;
  }
  ~Impl() {
    free_numeric();
    if (symbolic)
      umfpack_di_free_symbolic(&symbolic);
  }
  void free_numeric() {
    if (numeric)
      umfpack_di_free_numeric(&numeric);
    numeric = nullptr;
  }
};

std::unique_ptr<SparseFactorization> make_sparse_factorization(SolverConfig::LinearSolver kind) {
  if (kind == SolverConfig::LinearSolver::cholmod)
    return std::make_unique<SymmetricCholesky>();
  return std::make_unique<SparseDirectLU>(kind);
}

struct SymmetricCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  Eigen::SparseMatrix<double> lower; // lower triangle of the symmetric part (CHOLMOD stype -1)
  bool valid = false;

  Impl() {
    cholmod_start(&common);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_METIS;
    common.postorder = 1;
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.quick_return_if_not_posdef = 1;
    common.print = 0;
  }
  ~Impl() {
    if (factor)
      cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  void set_lower(const Matrix& a) {
    Matrix at = a.transpose();
    Matrix s = 0.5 * (a + at);
    lower = s.triangularView<Eigen::Lower>();
    lower.makeCompressed();
  }
  cholmod_sparse view() {
    cholmod_sparse v{};
    v.nrow = v.ncol = static_cast<std::size_t>(lower.rows());
    v.nzmax = static_cast<std::size_t>(lower.nonZeros());
    v.p = lower.outerIndexPtr();
    v.i = lower.innerIndexPtr();
    v.x = lower.valuePtr();
    v.stype = -1;
    v.itype = CHOLMOD_INT;
    v.xtype = CHOLMOD_REAL;
    v.dtype = CHOLMOD_DOUBLE;
    v.sorted = 1;
    v.packed = 1;
    return v;
  }
};

SymmetricCholesky::SymmetricCholesky()
    : impl_(std::make_unique<Impl>()) {}

SymmetricCholesky::~SymmetricCholesky() = default;

void SymmetricCholesky::analyze(const Matrix& a) {
  Impl& m = *impl_;
  m.valid = false;
  if (m.factor)
    cholmod_free_factor(&m.factor, &m.common);
  m.set_lower(a);
  cholmod_sparse v = m.view();
  m.factor = cholmod_analyze(&v, &m.common);
  if (!m.factor)
    throw std::runtime_error("SymmetricCholesky::analyze: CHOLMOD analysis failed (status " +
                             std::to_string(m.common.status) + ")");
}

bool SymmetricCholesky::factorize(const Matrix& a) {
  Impl& m = *impl_;
  m.valid = false;
  if (!m.factor || static_cast<std::size_t>(a.rows()) != m.factor->n)
    return false;
  m.set_lower(a);
  double d = 0.0;
  for (Eigen::Index k = 0; k < m.lower.outerSize(); ++k)
    for (Matrix::InnerIterator it(m.lower, k); it; ++it)
      if (it.row() == it.col())
        d = std::max(d, std::abs(it.value()));
  if (!(d > 0.0) || !std::isfinite(d))
    return false;
  cholmod_sparse v = m.view();
  // Shifts tried in turn; a failed attempt stops at the first non-positive pivot.
  for (double sigma = 0.0; sigma <= 1e2 * d; sigma = sigma == 0.0 ? 1e-8 * d : 10.0 * sigma) {
    double beta[2] = {sigma, 0.0};
    cholmod_factorize_p(&v, beta, nullptr, 0, m.factor, &m.common);
    if (m.common.status == CHOLMOD_OK && m.factor->minor == m.factor->n) {
      shift_ = sigma;
      m.valid = true;
      return true;
    }
  }
  return false;
}

Eigen::VectorXd SymmetricCholesky::solve(const Eigen::VectorXd& b) const {
  Impl& m = *impl_;
  Eigen::VectorXd x(b.size());
  if (!m.valid || static_cast<std::size_t>(b.size()) != m.factor->n) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  cholmod_dense bv{};
  bv.nrow = m.factor->n;
  bv.ncol = 1;
  bv.nzmax = bv.nrow;
  bv.d = bv.nrow;
  bv.x = const_cast<double*>(b.data()); // read only (CHOLMOD's interface is not const)
  bv.xtype = CHOLMOD_REAL;
  bv.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* xs = cholmod_solve(CHOLMOD_A, m.factor, &bv, &m.common);
  if (!xs) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  std::copy_n(static_cast<const double*>(xs->x), x.size(), x.data());
  cholmod_free_dense(&xs, &m.common);
  return x;
}

double SymmetricCholesky::factor_entries() const {
  const Impl& m = *impl_;
  if (!m.valid)
    return 0.0;
  return m.common.lnz;
}

SparseDirectLU::SparseDirectLU(SolverConfig::LinearSolver kind)
    : kind_(kind)
    , impl_(std::make_unique<Impl>()) {}

SparseDirectLU::~SparseDirectLU() = default;

void SparseDirectLU::analyze(const Matrix& a) {
  if (kind_ == SolverConfig::LinearSolver::eigen_lu) {
    impl_->eigen_lu.analyzePattern(a);
    impl_->eigen_valid = false;
    return;
  }
  if (!a.isCompressed())
    throw std::logic_error("SparseDirectLU::analyze: matrix not compressed");
  Impl& m = *impl_;
  m.free_numeric();
  if (m.symbolic)
    umfpack_di_free_symbolic(&m.symbolic);
  m.symbolic = nullptr;
  m.n = static_cast<int>(a.rows());
  const int status = umfpack_di_symbolic(m.n, m.n, a.outerIndexPtr(), a.innerIndexPtr(),
                                         a.valuePtr(), &m.symbolic, m.control, m.info);
  if (status != UMFPACK_OK) {
    m.symbolic = nullptr;
    throw std::runtime_error("SparseDirectLU::analyze: UMFPACK symbolic failed (status " +
                             std::to_string(status) + ")");
  }
}

bool SparseDirectLU::factorize(const Matrix& a) {
  if (kind_ == SolverConfig::LinearSolver::eigen_lu) {
    impl_->eigen_lu.factorize(a);
    impl_->eigen_valid = impl_->eigen_lu.info() == Eigen::Success;
    return impl_->eigen_valid;
  }
  Impl& m = *impl_;
  m.free_numeric();
  if (!m.symbolic || a.rows() != m.n)
    return false;
  const int status = umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(),
                                        m.symbolic, &m.numeric, m.control, m.info);
  // UMFPACK_WARNING_singular_matrix also leaves a numeric object: treat it as a failure (the
  // caller shifts the matrix), like Eigen's SparseLU.
  if (status != UMFPACK_OK) {
    m.free_numeric();
    return false;
  }
  return true;
}

Eigen::VectorXd SparseDirectLU::solve(const Eigen::VectorXd& b) const {
  if (kind_ == SolverConfig::LinearSolver::eigen_lu)
    return impl_->eigen_lu.solve(b);
  Impl& m = *impl_;
  Eigen::VectorXd x(b.size());
  if (!m.numeric || b.size() != m.n) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  double info[UMFPACK_INFO];
  // Ap/Ai/Ax are read only for iterative refinement, which is off (IRSTEP = 0).
  const int status = umfpack_di_solve(UMFPACK_A, nullptr, nullptr, nullptr, x.data(), b.data(),
                                      m.numeric, m.control, info);
  if (status != UMFPACK_OK)
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
  return x;
}

double SparseDirectLU::factor_entries() const {
  if (kind_ == SolverConfig::LinearSolver::eigen_lu)
    return impl_->eigen_valid
               ? static_cast<double>(impl_->eigen_lu.nnzL() + impl_->eigen_lu.nnzU())
               : 0.0;
  if (!impl_->numeric)
    return 0.0;
  int lnz = 0, unz = 0, n_row = 0, n_col = 0, nz_udiag = 0;
  umfpack_di_get_lunz(&lnz, &unz, &n_row, &n_col, &nz_udiag, impl_->numeric);
  return static_cast<double>(lnz) + unz;
}

} // namespace mesowall::dpd
