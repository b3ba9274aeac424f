// Newton's sparse factorizations (solvers/sparse_direct.h): each one inverts what it claims to
// (checked against a dense LU of the same matrix), and a pressurised tube swept with each of them
// reaches the same equilibria to within what the force tolerance allows.
#include "scene_test_support.h"

#include <mesowall/dpd/run.h>
#include <mesowall/dpd/solvers/sparse_direct.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace mesowall::dpd;

namespace {

/// A sparse non-symmetric, indefinite matrix with a symmetric pattern (like Newton's tangent
/// under follower pressure): a 1D chain of 3x3 blocks, random entries, a few negative diagonal
/// entries.
Eigen::SparseMatrix<double> chain_matrix(int n_blocks, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  const int n = 3 * n_blocks;
  for (int b = 0; b < n_blocks; ++b)
    for (int c = b - 1; c <= b + 1; ++c) {
      if (c < 0 || c >= n_blocks)
        continue;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          t.emplace_back(3 * b + i, 3 * c + j, u(rng));
    }
  for (int k = 0; k < n; ++k)
    t.emplace_back(k, k, k % 7 == 3 ? -8.0 : 8.0);
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

Eigen::VectorXd dense_solve(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b) {
  return Eigen::MatrixXd(a).partialPivLu().solve(b);
}

} // namespace

TEST(SparseDirectLU, UmfpackAndEigenLuSolveANonSymmetricIndefiniteMatrixLikeADenseLu) {
  const auto a = chain_matrix(40, 3);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), -1.0, 2.0);
  const Eigen::VectorXd ref = dense_solve(a, b);
  for (auto kind : {SolverConfig::LinearSolver::umfpack, SolverConfig::LinearSolver::eigen_lu}) {
    SparseDirectLU lu(kind);
    lu.analyze(a);
    ASSERT_TRUE(lu.factorize(a));
    EXPECT_TRUE(lu.exact());
    EXPECT_GT(lu.factor_entries(), 0.0);
    const Eigen::VectorXd x = lu.solve(b);
    EXPECT_LT((x - ref).norm(), 1e-10 * ref.norm()) << static_cast<int>(kind);
    // The factorization does not read the matrix after factorize(): changing it leaves the solve.
    auto changed = a;
    changed.coeffs() *= 3.0;
    EXPECT_LT((lu.solve(b) - ref).norm(), 1e-10 * ref.norm());
    // Refactorizing with the same pattern gives the new matrix's solution.
    ASSERT_TRUE(lu.factorize(changed));
    EXPECT_LT((lu.solve(b) - ref / 3.0).norm(), 1e-10 * ref.norm());
  }
}

TEST(SparseDirectLU, SingularMatrixIsReportedAsAFailedFactorization) {
  auto a = chain_matrix(10, 5);
  for (int k = 0; k < a.outerSize(); ++k) // zero column 4
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it)
      if (it.col() == 4)
        it.valueRef() = 0.0;
  for (auto kind : {SolverConfig::LinearSolver::umfpack, SolverConfig::LinearSolver::eigen_lu}) {
    SparseDirectLU lu(kind);
    lu.analyze(a);
    EXPECT_FALSE(lu.factorize(a)) << static_cast<int>(kind);
  }
}

TEST(SymmetricCholesky, InvertsTheShiftedSymmetricPart) {
  const auto a = chain_matrix(30, 7);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), 1.0, -1.0);
  SymmetricCholesky chol;
  EXPECT_FALSE(chol.exact());
  chol.analyze(a);
  ASSERT_TRUE(chol.factorize(a));
  // The symmetric part has negative diagonal entries of -8: indefinite, so a shift was needed,
  // and it is the smallest of the sequence 1e-8 d, 1e-7 d, ... (d = 8 + the random diagonal
  // contributions) that makes it positive definite.
  const Eigen::MatrixXd s = 0.5 * (Eigen::MatrixXd(a) + Eigen::MatrixXd(a).transpose());
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()(0);
  ASSERT_LT(lambda_min, 0.0);
  EXPECT_GT(chol.shift(), -lambda_min);
  EXPECT_LT(chol.shift(), -10.0 * lambda_min + 1e-300);
  const Eigen::MatrixXd shifted =
      s + chol.shift() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  const Eigen::VectorXd ref = shifted.ldlt().solve(b);
  EXPECT_LT((chol.solve(b) - ref).norm(), 1e-9 * ref.norm());
}

TEST(NewtonLinearSolver, TubeSweepReachesTheSameEquilibriaWithEveryFactorization) {
  // The table-1 neo_hookean tube at the paper's resolution, 0-20 kPa in 4 steps, force tolerance
  // 1e-8. Newton's direction depends on the factorization (GMRES on the tangent is solved only to
  // its forcing tolerance), so the iterates differ; the converged states may differ by what a
  // relative force residual of 1e-8 allows: |dx| <~ |r| / lambda_min(K) ~ 1e-8 * (load scale /
  // smallest stiffness), far below 1e-6 of the tube radius here. Eigen's SparseLU (the
  // reference) and UMFPACK are independent libraries.
  auto config = mesowall::dpd::test::table1_tube("tube", MatrixConfig::Model::neo_hookean);
  config.load_path = mesowall::dpd::test::pressure_ramp(4, 5.0);
  config.solver.linear_solver = SolverConfig::LinearSolver::eigen_lu;
  Scene ref_scene = build_scene(config);
  const DpdRun ref = run_quasi_static(ref_scene);
  ASSERT_TRUE(ref.completed);
  for (auto kind : {SolverConfig::LinearSolver::umfpack, SolverConfig::LinearSolver::cholmod}) {
    config.solver.linear_solver = kind;
    Scene scene = build_scene(config);
    const DpdRun run = run_quasi_static(scene);
    ASSERT_TRUE(run.completed) << static_cast<int>(kind);
    const double dx = (scene.particles.x - ref_scene.particles.x).cwiseAbs().maxCoeff();
    EXPECT_LT(dx, 1e-6 * config.geometry.radius) << static_cast<int>(kind);
    for (const char* q : {"lambda_theta", "lambda_z"}) {
      const auto a = run.table.column(q), b = ref.table.column(q);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_NEAR(a[k], b[k], 1e-7) << q << " row " << k << " kind " << static_cast<int>(kind);
    }
  }
}
