// Peel ensembles: doubling the mean inter-layer stiffness raises the peel force (paper fig. 8a),
// seeds run in parallel and give the same result as sequential runs.
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace mesowall::dpd;

namespace {
double ensemble_force(const PeelResult& e) {
  const auto a = e.mean.column("delamination_length_mm");
  return mean_peel_force(e.mean, a.front() + 0.3, a.back() - 0.3);
}
} // namespace

TEST(PeelEnsemble, DoublingMeanKmmRaisesThePeelForce) {
  auto c = peel_test::small_matrix_strip();
  c.seeds = {1, 2, 3};
  c.n_threads = 2;
  const PeelResult base = run_peel(c);
  c.k_mm_mean *= 2.0;
  c.k_mm_sd *= 2.0;
  const PeelResult doubled = run_peel(c);
  const double f1 = ensemble_force(base), f2 = ensemble_force(doubled);
  std::printf("ensemble peel force: k_mm %.3f -> %.4e, k_mm %.3f -> %.4e mN/mm (%.2fx)\n",
              0.5 * c.k_mm_mean, f1, c.k_mm_mean, f2, f2 / f1);
  EXPECT_GT(f2, 1.1 * f1);
  // the interface toughness doubles exactly with k_mm (same l_crit draws)
  EXPECT_NEAR(doubled.runs[0].interface_toughness / base.runs[0].interface_toughness, 2.0, 0.1);
}

// Paper figure 7: the 30 deg peel force exceeds the 60 deg one (fibres closer to the pulling
// direction y stiffen the arms). Measured at the cases' default drive (grip travel l_crit / 50 per
// step), a fast, inertia-dominated peel; in the quasi-static limit both tend to G/2, which does
// not depend on the fibre angle (see docs/peel.md).
TEST(PeelEnsemble, ThirtyDegreeFibresPeelHarderThanSixtyDegreeFibres) {
  double f[2];
  const double angles[2] = {30.0, 60.0};
  for (int k = 0; k < 2; ++k) {
    auto c = peel_test::small_fibre_strip(angles[k]);
    c.seeds = {1, 2, 3};
    c.n_threads = 2;
    f[k] = ensemble_force(run_peel(c));
  }
  std::printf("ensemble peel force: 30 deg %.4e, 60 deg %.4e mN/mm (%.3fx)\n", f[0], f[1],
              f[0] / f[1]);
  EXPECT_GT(f[0], f[1]);
}

TEST(PeelEnsemble, ParallelSeedsGiveTheSequentialResults) {
  auto c = peel_test::small_matrix_strip();
  c.seeds = {11, 12};
  c.end_displacement = 0.4;
  c.n_threads = 2;
  const PeelResult par = run_peel(c);
  for (std::size_t k = 0; k < c.seeds.size(); ++k) {
    const PeelRun seq = run_peel_seed(c, c.seeds[k]);
    ASSERT_EQ(seq.table.rows.size(), par.runs[k].table.rows.size());
    EXPECT_TRUE(seq.table.rows == par.runs[k].table.rows) << "seed " << c.seeds[k];
  }
  // the mean is the mean of the runs, row by row
  const auto m = par.mean.column("peel_force_per_width_mN_per_mm");
  const auto f0 = par.runs[0].table.column("peel_force_per_width_mN_per_mm");
  const auto f1 = par.runs[1].table.column("peel_force_per_width_mN_per_mm");
  for (std::size_t i = 0; i < m.size(); ++i)
    EXPECT_NEAR(m[i], 0.5 * (f0[i] + f1[i]), 1e-15 + 1e-12 * std::abs(m[i]));
}
