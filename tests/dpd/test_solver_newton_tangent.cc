// Newton on the table-1 tube with the wlc_pow matrix: the tangent includes the derivative of the
// state-dependent coefficients (WLC kBT/p from the particle thickness, the area constraint's
// h_t), so Newton converges quadratically on R(x) = F(x; c(x)); with the frozen-coefficient
// tangent alone it converged linearly (19-20 iterations per 1 kPa step to 1e-8). And the
// load-step predictor changes the iterations, not the equilibrium.
#include <mesowall/dpd/run.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace mesowall::dpd;

namespace {

SceneConfig wlc_tube(int p_max_kPa) {
  SceneConfig c;
  c.name = "newton_tangent_tube";
  c.geometry.kind = GeometryConfig::Kind::tube;
  c.geometry.radius = 4.745;
  c.geometry.thickness = 0.43;
  c.geometry.l0 = 1.485;
  c.geometry.length = 15.4917;
  c.fibres.layout = FibreConfig::Layout::two_fibre;
  c.fibres.alpha_deg = 30.0;
  c.fibres.l0 = 1.484;
  c.fibres.diagonal = {996.6, 524.6};
  c.matrix.model = MatrixConfig::Model::wlc_pow;
  c.matrix.mu0 = 7.64;
  c.matrix.l_max_ratio = 5.0;
  c.matrix.pow_exponent = 2.0;
  c.solver.method = SolverConfig::Method::newton;
  c.solver.force_tolerance = 1e-8;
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
