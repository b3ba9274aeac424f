// Newton on the table-1 tube with the wlc_pow matrix: the tangent includes the derivative of the
// state-dependent coefficients (WLC kBT/p from the particle thickness, the area constraint's
// h_t), so Newton converges quadratically on R(x) = F(x; c(x)); with the frozen-coefficient
// tangent alone it converged linearly (19-20 iterations per 1 kPa step to 1e-8). And the
// load-step predictor changes the iterations, not the equilibrium.
#include <mesowall/dpd/run.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace mesowall::dpd;

namespace {

SceneConfig wlc_tube(int p_max_kPa) {
  SceneConfig c = test::table1_tube("newton_tangent_tube", MatrixConfig::Model::wlc_pow);
  for (int k = 0; k <= p_max_kPa; ++k) {
    LoadStep s;
    s.pressure_kPa = k;
    c.load_path.push_back(s);
  }
  return c;
}

} // namespace

TEST(SolverNewtonTangent, WlcPowTubeConvergesInFewIterationsPerStepAndPredictorKeepsTheAnswer) {
  const SceneConfig c = wlc_tube(4);
  RunOptions with, without;
  without.predictor = false;
  const DpdRun a = run_quasi_static(c, with), b = run_quasi_static(c, without);
  ASSERT_TRUE(a.completed) << a.failure;
  ASSERT_TRUE(b.completed) << b.failure;
  for (std::size_t k = 0; k < a.iterations_per_step.size(); ++k)
    std::printf("P = %zu kPa: %d Newton iterations with the predictor, %d without\n", k,
                a.iterations_per_step[k], b.iterations_per_step[k]);
  // quadratic convergence from 3 kPa on (the fibres are taut, the step is in the basin)
  for (std::size_t k = 3; k < a.iterations_per_step.size(); ++k) {
    EXPECT_LE(a.iterations_per_step[k], 6) << "step " << k;
    EXPECT_LE(b.iterations_per_step[k], 6) << "step " << k;
  }
  for (const char* col : {"lambda_theta", "lambda_z", "r_in_mm", "thickness_mm"}) {
    const auto va = a.table.column(col), vb = b.table.column(col);
    ASSERT_EQ(va.size(), vb.size());
    for (std::size_t k = 0; k < va.size(); ++k)
      EXPECT_NEAR(va[k], vb[k], 1e-6 * std::abs(vb[k])) << col << " at step " << k;
  }
  for (double r : a.table.column("residual"))
    EXPECT_LE(r, c.solver.force_tolerance);
}
