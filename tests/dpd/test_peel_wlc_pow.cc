// The peel scene with the paper's matrix model, wlc_pow (WLC + POW springs, eqs. 2.7-2.9, and the
// area constraint of eq. 2.10): the scene holds exactly those terms, a run is stable and its
// energy audit (which books the per-step coefficient updates as coefficient work) closes.
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::dpd;

namespace {
PeelConfig wlc_pow_strip() {
  auto c = peel_test::small_fibre_strip(30.0);
  c.matrix.model = MatrixConfig::Model::wlc_pow;
  c.matrix.l_max_ratio = 5.0; // table 4 / table 1
  c.matrix.pow_exponent = 2.0;
  c.matrix.k_a = -1.0; // default k_a = mu0
  return c;
}

bool has_term(const Scene& s, const std::string& name) { return s.find_term(name) != nullptr; }
} // namespace

TEST(PeelWlcPow, SceneHoldsTheWlcPowSpringsAndTheAreaConstraintInsteadOfTheNeoHookeanNetwork) {
  auto c = wlc_pow_strip();
  const PeelScene ps = build_peel_scene(c, 1);
  EXPECT_TRUE(has_term(ps.scene, "wlc_pow_springs"));
  EXPECT_TRUE(has_term(ps.scene, "area_constraint"));
  EXPECT_FALSE(has_term(ps.scene, "neo_hookean_matrix"));
  EXPECT_TRUE(has_term(ps.scene, "fibre_springs"));
  EXPECT_TRUE(has_term(ps.scene, "layer_bonds"));
  // the folded start state is isometric: the WLC+POW springs are stress-free there
  Positions f = Positions::Zero(3, ps.scene.particles.size());
  ps.scene.find_term("wlc_pow_springs")->add_forces(ps.scene.particles.x, f);
  ps.scene.find_term("area_constraint")->add_forces(ps.scene.particles.x, f);
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-9 * c.matrix.mu0 * c.thickness * c.l0);
  // k_a = 0: no area term at all
  c.matrix.k_a = 0.0;
  EXPECT_FALSE(has_term(build_peel_scene(c, 1).scene, "area_constraint"));
  // the neo-Hookean scene has neither
  c.matrix.model = MatrixConfig::Model::neo_hookean;
  const PeelScene nh = build_peel_scene(c, 1);
  EXPECT_TRUE(has_term(nh.scene, "neo_hookean_matrix"));
  EXPECT_FALSE(has_term(nh.scene, "wlc_pow_springs"));
}

TEST(PeelWlcPow, ShortRunIsStableAndItsEnergyAuditClosesWithin2Percent) {
  auto c = wlc_pow_strip();
  c.end_displacement = 1.0; // mm of grip travel: past the pre-crack, about half the strip
  const PeelRun r = run_peel_seed(c, 2);
  for (const auto& row : r.table.rows)
    for (double v : row)
      ASSERT_TRUE(std::isfinite(v));
  const EnergyAudit& a = r.audit;
  std::printf("wlc_pow peel: %ld steps, broken %ld/%ld, W %.4e, U %.3e, broken %.3e, DPD %.3e, "
              "drag %.3e, K %.3e, coefficient work %.3e, residual %.2e (%.4f%%), %.2f s CPU\n",
              r.n_steps, r.n_broken, r.n_bonds, a.drive_work, a.potential - a.potential0,
              a.broken, a.dissipated, a.drag_dissipated, a.kinetic - a.kinetic0,
              a.coefficient_work, a.residual(), 100 * a.residual() / a.drive_work,
              r.cpu_seconds);
  ASSERT_GT(a.drive_work, 0.0);
  EXPECT_GT(r.n_broken, r.n_bonds / 4); // the front moved
  EXPECT_LT(std::abs(a.residual()), 0.02 * a.drive_work);
  EXPECT_LE(r.max_step_ratio, c.time_step_safety + 1e-12);
  // the audit closes row by row too
  const auto w = r.table.column("drive_work_mJ");
  const auto res = r.table.column("audit_residual_mJ");
  for (std::size_t i = 1; i < w.size(); ++i)
    EXPECT_LE(std::abs(res[i]), 0.02 * std::abs(w[i]) + 1e-12) << "row " << i;
}
