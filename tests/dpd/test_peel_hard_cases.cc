// Peel test hard cases: many bonds breaking in one step, a layer fully released, the time step
// bounded by the stiffest term, and the truncated normal draws of table 4.
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mesowall::dpd;

namespace {
bool table_finite(const mesowall::Table& t) {
  for (const auto& row : t.rows)
    for (double v : row)
      if (!std::isfinite(v))
        return false;
  return true;
}
} // namespace

TEST(PeelHardCases, ManyBondsBreakingInOneStepDoNotBlowUp) {
  auto c = peel_test::small_matrix_strip();
  c.k_mm_sd = 0.0;
  c.l_crit_sd = 0.0;          // a whole row reaches l_crit together
  c.travel_per_step = 0.015;  // and the grips move 3/4 l_crit per step
  const PeelRun r = run_peel_seed(c, 3);
  EXPECT_TRUE(r.fully_released);
  EXPECT_GE(r.max_broken_in_one_step, 5); // a full row (5-6 bonds across 1 mm)
  EXPECT_TRUE(table_finite(r.table));
  EXPECT_LE(r.max_step_ratio, c.time_step_safety + 1e-12);
  EXPECT_LT(std::abs(r.audit.residual()), 0.02 * r.audit.drive_work);
}

TEST(PeelHardCases, FullyReleasedLayersKeepMovingWithoutNaN) {
  auto c = peel_test::small_matrix_strip();
  c.release_travel = 1.0; // follow the two free layers for 1 mm of grip travel
  const PeelRun r = run_peel_seed(c, 4);
  ASSERT_TRUE(r.fully_released);
  EXPECT_TRUE(table_finite(r.table));
  const auto bb = r.table.column("broken_bonds");
  EXPECT_EQ(static_cast<long>(bb.back()), r.n_bonds);
  // no load path remains: the late grip force is far below the peak
  const auto f = r.table.column("peel_force_per_width_mN_per_mm");
  double fmax = 0.0;
  for (double v : f)
    fmax = std::max(fmax, std::abs(v));
  EXPECT_LT(std::abs(f.back()), 0.5 * fmax);
}

TEST(PeelHardCases, TimeStepStaysBelowTheStableLimitOfTheStiffestTerm) {
  // fibres (k1 = 996.6 kPa, k2 = 524.6) make the fibre springs the stiffest term by far
  auto c = peel_test::small_fibre_strip(30.0);
  c.end_displacement = 0.3;
  const PeelRun r = run_peel_seed(c, 5);
  EXPECT_TRUE(table_finite(r.table));
  EXPECT_GT(r.max_step_ratio, 0.0);
  EXPECT_LE(r.max_step_ratio, c.time_step_safety + 1e-12);
  // independent bound from the start state: dt <= 2 sqrt(m / k_fibre_bond_max)
  PeelScene ps = build_peel_scene(c, 5);
  double kmax = 0.0;
  for (const auto& t : ps.scene.terms)
    kmax = std::max(kmax, t->stiffness_bound(ps.scene.particles.x));
  EXPECT_LE(r.time_step, 2.0 * std::sqrt(r.particle_mass / kmax));
}

TEST(PeelDraws, ResampledNormalIsTheNormalTruncatedAtZero) {
  // SD 100% of the mean (figure 8b): E[X | X > 0] = mu + sigma phi(1) / Phi(1)
  const std::size_t n = 200000;
  const auto v = draw_positive_normal(n, 0.01, 0.01, PeelConfig::Truncation::resample, 0.0, 7, 2);
  double s = 0.0, mn = 1.0;
  for (double x : v) {
    s += x;
    mn = std::min(mn, x);
  }
  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * M_PI), Phi1 = 0.5 * std::erfc(-1.0 / std::sqrt(2.0));
  const double expected = 0.01 * (1.0 + phi1 / Phi1);
  EXPECT_GT(mn, 0.0);
  EXPECT_NEAR(s / n, expected, 0.01 * expected);
  // clamp: the fraction of draws replaced is Phi(-1)
  const auto w = draw_positive_normal(n, 0.01, 0.01, PeelConfig::Truncation::clamp, 1e-3, 7, 2);
  std::size_t clamped = 0;
  for (double x : w)
    clamped += (x == 1e-5);
  EXPECT_NEAR(static_cast<double>(clamped) / n, 1.0 - Phi1, 0.005);
}
