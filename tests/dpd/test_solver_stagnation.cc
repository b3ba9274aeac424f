// Newton's stagnation shift (EquilibriumOptions::stagnation_steps): the coarsest tube of the
// refinement study (table-1 tube at twice the matrix and fibre spacing: 10 particles per ring)
// pressurised from the stress-free state in the case's 10 load steps of 2 kPa.
#include "scene_test_support.h"

#include <mesowall/dpd/run.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace mesowall::dpd;

namespace {

SceneConfig coarse_table1_tube(int stagnation_steps) {
  GeometryConfig g = test::table1_tube_geometry();
  g.l0 *= 2.0;
  SceneConfig c = test::two_fibre_scene("coarse_tube", g, 2.0 * 1.484,
                                        MatrixConfig::Model::neo_hookean);
  c.solver.max_iterations = 200;
  c.solver.stagnation_steps = stagnation_steps;
  c.load_path = test::pressure_ramp(10, 2.0);
  return c;
}

int total(const std::vector<int>& v) {
  int s = 0;
  for (int x : v)
    s += x;
  return s;
}

} // namespace

TEST(NewtonStagnationShift, CoarseTubeReaches20KpaFromTheStressFreeStateOnlyWithIt) {
  RunOptions o;
  o.throw_on_failure = false;
  const SceneConfig with = coarse_table1_tube(2), without = coarse_table1_tube(0);
  const DpdRun a = run_quasi_static(with, o);
  const DpdRun b = run_quasi_static(without, o);
  std::printf("coarse tube (%ld particles), 0-20 kPa in 10 steps: with the shift %s, %d Newton "
              "iterations (first step %d); without: %s after %zu steps (%s)\n",
              a.n_particles, a.completed ? "completed" : "failed", total(a.iterations_per_step),
              a.iterations_per_step.size() > 1 ? a.iterations_per_step[1] : -1,
              b.completed ? "completed" : "failed", b.table.rows.size(), b.failure.c_str());
  ASSERT_TRUE(a.completed) << a.failure;
  EXPECT_EQ(a.table.rows.size(), 11u);
  for (double r : a.table.column("residual"))
    EXPECT_LE(r, with.solver.force_tolerance);
  // No step needed a cut: the first step converges within the first attempt's 200 iterations.
  for (int c : a.cuts_per_step)
    EXPECT_EQ(c, 0);
  // The reference behaviour (the crawl this option removes) still fails, so the test can fail.
  EXPECT_FALSE(b.completed);
}

TEST(NewtonStagnationShift, LeavesThePaperTubeSweepUnchanged) {
  // Paper mesh: no step stagnates, so the option changes neither the iterations nor the state.
  SceneConfig c = test::table1_tube("paper_tube", MatrixConfig::Model::neo_hookean);
  c.solver.max_iterations = 200;
  c.load_path = test::pressure_ramp(4, 1.0);
  SceneConfig off = c;
  off.solver.stagnation_steps = 0;
  const DpdRun a = run_quasi_static(c), b = run_quasi_static(off);
  ASSERT_TRUE(a.completed && b.completed);
  EXPECT_EQ(a.iterations_per_step, b.iterations_per_step);
  const auto la = a.table.column("lambda_z"), lb = b.table.column("lambda_z");
  for (std::size_t k = 0; k < la.size(); ++k)
    EXPECT_NEAR(la[k], lb[k], 1e-9);
}
