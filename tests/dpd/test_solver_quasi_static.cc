// Quasi-static solvers (Newton, FIRE) and load stepping on hand-made spring networks whose
// equilibrium is known in closed form (scalar root of the spring law, found by bisection here).
#include "test_scene_mock_terms.h"

#include <mesowall/dpd/solvers/load_stepping.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace mesowall::dpd;
using mesowall::dpd::testing::MockDeadLoad;
using mesowall::dpd::testing::MockSprings;

namespace {

/// Root of g on [a, b] by bisection (independent of the solvers under test).
double bisect(const std::function<double(double)>& g, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((g(a) < 0) == (g(m) < 0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

/// A chain of n particles along x with rest spacing 1, a dead load on the last particle.
struct Chain {
  Scene scene;
  MockSprings* springs;
  MockDeadLoad* load;
  Constraints constraints;
  Chain(int n, int law, bool pin_first) {
    scene.particles.resize(n);
    for (int i = 0; i < n; ++i)
      scene.particles.x.col(i) << i, 0.0, 0.0;
    auto s = std::make_unique<MockSprings>();
    s->law = law;
    for (int i = 0; i + 1 < n; ++i)
      s->springs.push_back({i, i + 1, 1.0});
    springs = s.get();
    auto l = std::make_unique<MockDeadLoad>();
    l->particles = {n - 1};
    l->forces = {Eigen::Vector3d(1.0, 0.0, 0.0)};
    if (!pin_first) { // pulled at both ends
      l->particles.push_back(0);
      l->forces.push_back(Eigen::Vector3d(-1.0, 0.0, 0.0));
    }
    load = l.get();
    scene.terms.push_back(std::move(s));
    scene.terms.push_back(std::move(l));
    scene.force_unit = 1e-3;
    constraints.resize(n);
    for (int i = 0; i < n; ++i) {
      constraints.fix(i, 1);
      constraints.fix(i, 2);
    }
    if (pin_first)
      constraints.fix(0, 0);
  }
  double length() const {
    return scene.particles.x(0, scene.particles.size() - 1) - scene.particles.x(0, 0);
  }
};

/// A 3-particle chain of bounded-tension springs T = t_max tanh(u / s) (t_max = 1, s = 0.1,
/// pinned first particle), and the load applier that sets the end force to a load step's edge
/// force and restores the chain's constraints.
struct BoundedTensionChain {
  Chain chain{3, 1, true};
  LoadApplier apply;
  BoundedTensionChain() {
    chain.springs->t_max = 1.0;
    chain.springs->s = 0.1;
    apply = [this](Scene&, const LoadStep& load, const LoadStep&, Constraints& cons) {
      chain.load->factor = load.edge_force_mN;
      cons = chain.constraints;
    };
  }
  BoundedTensionChain(const BoundedTensionChain&) = delete; // apply refers to this chain
  BoundedTensionChain& operator=(const BoundedTensionChain&) = delete;
};

} // namespace

TEST(SolverQuasiStatic, NewtonReachesStiffeningChainEquilibriumToTolerance) {
  Chain c(6, 0, true);
  c.springs->k = 2.0;
  c.springs->k3 = 5.0;
  c.load->factor = 3.0;
  EquilibriumOptions o;
  o.tolerance = 1e-12;
  NewtonSolver newton(o);
  const SolveReport r = newton.solve(c.scene, c.constraints);
  ASSERT_TRUE(r.converged) << r.failure;
  EXPECT_LE(r.residual, 1e-12);
  const double u = bisect([](double u) { return 2 * u + 5 * u * u * u - 3.0; }, 0.0, 3.0);
  EXPECT_NEAR(c.length(), 5 * (1 + u), 1e-10);
  EXPECT_LT(r.iterations, 20);
  std::printf("newton: %d iterations, residual %.3g\n", r.iterations, r.residual);
}

TEST(SolverQuasiStatic, FireReachesSameEquilibriumAsClosedForm) {
  Chain c(6, 0, true);
  c.springs->k = 2.0;
  c.springs->k3 = 5.0;
  c.load->factor = 3.0;
  EquilibriumOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 100000;
  FireSolver fire(o);
  const SolveReport r = fire.solve(c.scene, c.constraints);
  ASSERT_TRUE(r.converged) << r.failure;
  const double u = bisect([](double u) { return 2 * u + 5 * u * u * u - 3.0; }, 0.0, 3.0);
  // |f| <= 1e-10 S and the chain's tangent stiffness >= 2 give a length error below ~1e-8.
  EXPECT_NEAR(c.length(), 5 * (1 + u), 1e-8);
  EXPECT_GT(fire.last_dt_max(), 0.0);
  std::printf("fire: %d iterations, residual %.3g, dt_max %.3g\n", r.iterations, r.residual,
              fire.last_dt_max());
}

TEST(SolverQuasiStatic, NewtonShiftHandlesSingularHessianOfUnpinnedChain) {
  // Pulled at both ends, nothing pinned: the x translation is a zero mode of the Hessian.
  Chain c(4, 0, false);
  c.springs->k = 1.0;
  c.springs->k3 = 1.0;
  c.load->factor = 0.5;
  EquilibriumOptions o;
  o.tolerance = 1e-12;
  NewtonSolver newton(o);
  const SolveReport r = newton.solve(c.scene, c.constraints);
  ASSERT_TRUE(r.converged) << r.failure;
  const double u = bisect([](double u) { return u + u * u * u - 0.5; }, 0.0, 1.0);
  EXPECT_NEAR(c.length(), 3 * (1 + u), 1e-10);
  // The translation mode is not excited: the centre stays put.
  EXPECT_NEAR(0.5 * (c.scene.particles.x(0, 0) + c.scene.particles.x(0, 3)), 1.5, 1e-8);
}

TEST(SolverQuasiStatic, LineSearchKeepsWlcLikeSpringInsideLmax) {
  // k u / (1 - (l/lmax)^2) with lmax = 2: a full Newton step from rest overshoots l_max.
  Chain c(2, 2, true);
  c.springs->k = 1.0;
  c.springs->l_max_ratio = 2.0;
  c.load->factor = 50.0;
  EquilibriumOptions o;
  o.tolerance = 1e-12;
  NewtonSolver newton(o);
  const SolveReport r = newton.solve(c.scene, c.constraints);
  ASSERT_TRUE(r.converged) << r.failure;
  const double l =
      bisect([](double l) { return (l - 1.0) / (1.0 - l * l / 4.0) - 50.0; }, 1.0, 2.0 - 1e-15);
  EXPECT_NEAR(c.length(), l, 1e-10);
  EXPECT_LT(c.length(), 2.0);
}

TEST(SolverQuasiStatic, LoadStepIsCutWhenTheFullIncrementFails) {
  // Bounded tension Tmax tanh(u/s): at F = 0.999 Tmax, a few Newton iterations from rest are not
  // enough; half and quarter increments are.
  BoundedTensionChain b;
  Chain& c = b.chain;
  EquilibriumOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 4;
  NewtonSolver newton(o);
  LoadStep from, to;
  to.edge_force_mN = 0.999;
  const LoadStepOutcome out = solve_load_step(c.scene, newton, b.apply, from, to, 0, 12);
  EXPECT_TRUE(out.report.converged);
  EXPECT_GE(out.n_cuts, 1);
  EXPECT_GE(out.n_substeps, 2);
  const double u = 0.1 * std::atanh(0.999);
  EXPECT_NEAR(c.length(), 2 * (1 + u), 1e-8);
  std::printf("cuts %d, substeps %d, iterations %d\n", out.n_cuts, out.n_substeps, out.iterations);
}

TEST(SolverQuasiStatic, ImpossibleLoadStopsWithClearMessage) {
  // Tension is bounded by Tmax = 1: F = 1.5 has no equilibrium.
  BoundedTensionChain b;
  Chain& c = b.chain;
  EquilibriumOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 30;
  NewtonSolver newton(o);
  LoadStep from, to;
  to.edge_force_mN = 1.5;
  try {
    solve_load_step(c.scene, newton, b.apply, from, to, 7, 4);
    FAIL() << "an impossible load step was reported as converged";
  } catch (const DivergenceError& e) {
    const std::string m = e.what();
    std::printf("message: %s\n", m.c_str());
    EXPECT_EQ(e.load_step(), 7);
    EXPECT_NE(m.find("load step 7"), std::string::npos);
    EXPECT_NE(m.find("iteration"), std::string::npos);
    EXPECT_NE(m.find("term '"), std::string::npos);
    EXPECT_NE(m.find("particle"), std::string::npos);
  }
  // The scene is left at the last converged sub-step: a finite, admissible state, F < Tmax.
  EXPECT_TRUE(c.scene.particles.x.allFinite());
  EXPECT_LT(c.load->factor, 1.0);
}

TEST(SolverQuasiStatic, FailingLoadStepStopsWithinItsIterationBudget) {
  // No equilibrium (F = 1.5 > Tmax): the load step must give up after at most
  // N + 2 max_cuts min(N, max(20, N/8)) solver iterations (load_stepping.h), say which limit it
  // hit, and leave the solver's own iteration limit unchanged.
  BoundedTensionChain b;
  Chain& c = b.chain;
  EquilibriumOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 200;
  NewtonSolver newton(o);
  LoadStep from, to;
  to.edge_force_mN = 1.5;
  const int max_cuts = 8, budget = 200 + 2 * max_cuts * 25;
  try {
    solve_load_step(c.scene, newton, b.apply, from, to, 3, max_cuts);
    FAIL() << "an impossible load step was reported as converged";
  } catch (const DivergenceError& e) {
    const std::string m = e.what();
    std::printf("message: %s\n", m.c_str());
    const auto at = m.find(" step cuts and ");
    ASSERT_NE(at, std::string::npos) << m;
    const int iterations = std::stoi(m.substr(at + 15));
    EXPECT_LE(iterations, budget);
    EXPECT_TRUE(m.find("minimum 2^-8") != std::string::npos ||
                m.find("more than 16 cuts") != std::string::npos)
        << m;
    EXPECT_NE(m.find("load step 3"), std::string::npos);
    EXPECT_NE(m.find("particle"), std::string::npos);
  }
  EXPECT_EQ(newton.options().max_iterations, 200);
  EXPECT_LT(c.load->factor, 1.0);
}

TEST(SolverQuasiStatic, FireStepFollowsTheStiffestTerm) {
  Chain c(4, 0, true);
  auto stiff = std::make_unique<MockSprings>();
  stiff->k = 1e4;
  stiff->springs.push_back({1, 2, 1.0});
  c.scene.terms.push_back(std::move(stiff));
  const double k = c.scene.stiffness_bound(c.scene.particles.x);
  EXPECT_EQ(c.scene.stiffest_term(c.scene.particles.x), "mock_springs");
  EXPECT_GE(k, 2e4); // the stiff spring's two end particles: at least 2 k
  EXPECT_NEAR(relaxation_step(c.scene), 1.0 / std::sqrt(k), 1e-15);
  c.load->factor = 1.0;
  EquilibriumOptions o;
  o.tolerance = 1e-9;
  o.max_iterations = 200000;
  FireSolver fire(o);
  const SolveReport r = fire.solve(c.scene, c.constraints);
  ASSERT_TRUE(r.converged) << r.failure;
  // springs 0-1 and 2-3 stretch by F/k = 1, the stiff pair (1-2: k + 1e4) by 1/(1 + 1e4).
  EXPECT_NEAR(c.length(), 3 + 2.0 + 1.0 / (1.0 + 1e4), 1e-6);
}
