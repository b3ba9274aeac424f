#pragma once
/// @file sparse_direct.h
/// @brief The sparse LU behind Newton's tangent solves: one interface over two libraries, chosen
/// by SolverConfig::LinearSolver. UMFPACK (SuiteSparse) with a METIS nested-dissection ordering
/// is the default: on the table-1 tube its factor holds 2-3x fewer entries than Eigen's SparseLU
/// with COLAMD and the gap widens with the particle count (docs/dpd-quasi-static.md "Linear
/// solver at scale"); Eigen's SparseLU stays selectable for comparison.

#include <mesowall/dpd/scene_config.h>

#include <Eigen/SparseCore>

#include <memory>

namespace mesowall::dpd {

/// A factorization of Newton's tangent (or of a matrix near it) that GMRES uses as its
/// preconditioner and, when exact(), whose solve is the Newton step itself. analyze() computes the
/// ordering and symbolic factorization of a pattern, factorize() the numbers for a matrix of that
/// pattern; solve() uses the last successful factorization and reads nothing else (the matrix may
/// change or go away after factorize()).
class SparseFactorization {
 public:
  using Matrix = Eigen::SparseMatrix<double>; // compressed, column major
  virtual ~SparseFactorization() = default;
  /// Ordering and symbolic factorization of a's pattern (a compressed).
  virtual void analyze(const Matrix& a) = 0;
  /// Numeric factorization for a (the pattern of the last analyze()); false if it failed.
  virtual bool factorize(const Matrix& a) = 0;
  /// The factorization's inverse applied to b.
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& b) const = 0;
  /// Stored entries of the factors (0 before a factorization).
  virtual double factor_entries() const = 0;
  /// True if solve() inverts the factorized matrix; false if it inverts an approximation of it
  /// (then only a preconditioner).
  virtual bool exact() const = 0;
};

/// The factorization a LinearSolver kind names: SparseDirectLU for umfpack / eigen_lu,
/// SymmetricCholesky for cholmod.
std::unique_ptr<SparseFactorization> make_sparse_factorization(SolverConfig::LinearSolver kind);

/// Supernodal Cholesky (CHOLMOD, METIS nested dissection) of the symmetric part of a matrix,
/// S = (A + A^T)/2 + sigma I, with the smallest shift sigma in {0, 1e-8 d, 1e-7 d, ..., 100 d} (d the
/// largest |diagonal entry|) for which S is positive definite. A preconditioner of A (exact()
/// false): half the entries of an LU and supernodal (BLAS-3) factor and solve.
class SymmetricCholesky : public SparseFactorization {
 public:
  SymmetricCholesky();
  ~SymmetricCholesky() override;
  void analyze(const Matrix& a) override;
  bool factorize(const Matrix& a) override;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override;
  double factor_entries() const override;
  bool exact() const override { return false; }
  /// The shift of the last successful factorization.
  double shift() const { return shift_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double shift_ = 0.0;
};

/// LU factorization of a square sparse matrix with partial pivoting (any sign pattern: Newton's
/// tangent is non-symmetric under follower pressure and may be indefinite). analyze() computes
/// the ordering and symbolic factorization of a pattern, factorize() the numbers for a matrix of
/// that pattern; solve() uses the last successful factorization and reads nothing else (the
/// matrix may change or go away after factorize()).
class SparseDirectLU : public SparseFactorization {
 public:
  explicit SparseDirectLU(SolverConfig::LinearSolver kind = SolverConfig::LinearSolver::umfpack);
  ~SparseDirectLU() override;
  SparseDirectLU(const SparseDirectLU&) = delete;
  SparseDirectLU& operator=(const SparseDirectLU&) = delete;

  void analyze(const Matrix& a) override;
  /// false also when the matrix is singular.
  bool factorize(const Matrix& a) override;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override;
  double factor_entries() const override;
  bool exact() const override { return true; }
  SolverConfig::LinearSolver kind() const { return kind_; }

 private:
  struct Impl;
  SolverConfig::LinearSolver kind_;
  std::unique_ptr<Impl> impl_;
};

} // namespace mesowall::dpd
