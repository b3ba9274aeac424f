// The linear-strategy seam of Newton's solver: the default direct strategy against dense solves,
// with each sparse factorization it can hold, its refusals, and a strategy plugged into
// NewtonSolver.
#include "scene_test_support.h"

#include <mesowall/dpd/run.h>
#include <mesowall/dpd/solvers/equilibrium.h>
#include <mesowall/dpd/solvers/linear_strategy.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace mesowall::dpd {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// A small sparse matrix: tridiagonal with diagonal d, off-diagonals a (upper) and b (lower).
SpMat tridiagonal(int n, double d, double a, double b) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, d + 0.1 * i);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, a);
      t.emplace_back(i + 1, i, b);
    }
  }
  SpMat m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

LinearSystem system_of(const SpMat& k, const Eigen::VectorXd& rhs, const std::vector<int>& dofs) {
  LinearSystem s;
  s.matrix = &k;
  s.rhs = &rhs;
  s.apply_tangent = [&k](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = k * v; };
  s.dof_of_free = &dofs;
  s.diag_scale = k.diagonal().cwiseAbs().maxCoeff();
  s.tolerance = 1e-12;
  return s;
}

TEST(LinearStrategy, DirectSolvesSymmetricAndNonSymmetricSystemsLikeADenseSolve) {
  const int n = 12;
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  std::vector<int> dofs(n);
  for (int i = 0; i < n; ++i)
    dofs[i] = i;
  // Every factorization the direct strategy can hold; an inexact one (cholmod: the symmetric
  // part) is a GMRES preconditioner, so its direction meets the tolerance, not the last bit.
  for (const auto kind : {SolverConfig::LinearSolver::umfpack, SolverConfig::LinearSolver::eigen_lu,
                          SolverConfig::LinearSolver::cholmod}) {
    auto strategy = make_direct_linear_strategy(kind);
    for (const double b : {-1.0, -0.4}) { // symmetric, then not
      const SpMat k = tridiagonal(n, 4.0, -1.0, b);
      LinearSystem s = system_of(k, rhs, dofs);
      s.symmetric = b == -1.0;
      Eigen::VectorXd dx;
      LinearStats stats;
      ASSERT_TRUE(strategy->solve(s, dx, stats));
      const Eigen::VectorXd ref = Eigen::MatrixXd(k).lu().solve(rhs);
      EXPECT_LT((dx - ref).norm(), 1e-10 * ref.norm())
          << "b = " << b << " kind " << static_cast<int>(kind);
      EXPECT_GE(stats.n_factorizations + stats.n_iterations, 1);
    }
  }
}

TEST(LinearStrategy, DirectRefusesAnIndefiniteTangentUnlessAllowed) {
  const int n = 6;
  SpMat k = tridiagonal(n, 1.0, -1.0, -1.0); // eigenvalues 1 - 2 cos(...) + ...: some negative
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(n);
  std::vector<int> dofs(n);
  for (int i = 0; i < n; ++i)
    dofs[i] = i;
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(k)).eigenvalues()(0),
            0.0);
  auto strategy = make_direct_linear_strategy();
  LinearSystem s = system_of(k, rhs, dofs);
  Eigen::VectorXd dx;
  LinearStats stats;
  s.allow_indefinite = false;
  EXPECT_FALSE(strategy->solve(s, dx, stats));
  s.allow_indefinite = true;
  ASSERT_TRUE(strategy->solve(s, dx, stats));
  EXPECT_LT((Eigen::MatrixXd(k) * dx - rhs).norm(), 1e-12 * rhs.norm());
}

/// Forwards to the direct strategy and counts the systems it was given.
class CountingStrategy : public LinearStrategy {
 public:
  std::string name() const override { return "counting"; }
  bool solve(const LinearSystem& s, Eigen::VectorXd& dx, LinearStats& stats) override {
    ++n_systems;
    n_nonsymmetric += s.symmetric ? 0 : 1;
    return inner_->solve(s, dx, stats);
  }
  int n_systems = 0, n_nonsymmetric = 0;

 private:
  std::unique_ptr<LinearStrategy> inner_ = make_direct_linear_strategy();
};

TEST(LinearStrategy, APluggedStrategySolvesEveryNewtonSystemWithTheSameResult) {
  // A pressurised open tube (follower load: non-symmetric systems) solved twice, with the
  // default strategy and with a forwarding one: the same iterations and positions to the bit.
  SceneConfig c = test::two_fibre_scene("tube", test::table1_tube_geometry(), 0.0,
                                        MatrixConfig::Model::neo_hookean);
  c.load_path = test::pressure_ramp(1, 2.0);
  Scene a = build_scene(c), b = build_scene(c);
  for (Scene* s : {&a, &b})
    dynamic_cast<LuminalPressure*>(s->find_term("luminal_pressure"))->set_pressure(2.0);
  Constraints fixed;
  fixed.resize(a.particles.size());
  pin_rigid_modes(a, fixed);
  EquilibriumOptions o;
  NewtonSolver plain(o), plugged(o);
  auto counting = std::make_shared<CountingStrategy>();
  plugged.set_linear_strategy(counting);
  const SolveReport ra = plain.solve(a, fixed);
  const SolveReport rb = plugged.solve(b, fixed);
  ASSERT_TRUE(ra.converged) << ra.failure;
  ASSERT_TRUE(rb.converged) << rb.failure;
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_GE(counting->n_systems, rb.iterations);
  EXPECT_GT(counting->n_nonsymmetric, 0);
  EXPECT_EQ((a.particles.x - b.particles.x).cwiseAbs().maxCoeff(), 0.0);
}

TEST(LinearStrategy, AStrategyInTheRunOptionsSolvesEveryNewtonSystemOfTheRun) {
  // A quasi-static run handed a strategy through RunOptions (the study's AMG is plugged in this
  // way): every Newton system of the run goes to it, and the run is the one of the default
  // strategy to the bit.
  SceneConfig c = test::two_fibre_scene("tube", test::table1_tube_geometry(), 0.0,
                                        MatrixConfig::Model::neo_hookean);
  c.load_path = test::pressure_ramp(2, 1.0);
  const DpdRun plain = run_quasi_static(c);
  RunOptions options;
  auto counting = std::make_shared<CountingStrategy>();
  options.linear_strategy = counting;
  const DpdRun plugged = run_quasi_static(c, options);
  ASSERT_TRUE(plain.completed);
  ASSERT_TRUE(plugged.completed);
  EXPECT_EQ(plain.iterations_per_step, plugged.iterations_per_step);
  int iterations = 0;
  for (int i : plugged.iterations_per_step)
    iterations += i;
  EXPECT_GE(counting->n_systems, iterations);
  EXPECT_GT(counting->n_nonsymmetric, 0);
  for (const char* q : {"lambda_theta", "lambda_z"})
    EXPECT_EQ(plain.table.column(q), plugged.table.column(q)) << q;
}

} // namespace
} // namespace mesowall::dpd
