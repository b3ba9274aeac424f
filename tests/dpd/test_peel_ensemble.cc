// Peel ensembles: doubling the mean inter-layer stiffness raises the peel force (paper fig. 8a),
// seeds run in parallel and give the same result as sequential runs.
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>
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

// Paper figure 7 claims that the 30 deg peel force exceeds the 60 deg one. In this model the
// peel force of a T-peel with (nearly) inextensible membrane arms is G/2 in the quasi-static
// limit plus, at speed, the momentum flux ~ rho_A v^2 of the arms: neither depends on the fibre
// angle. Reference (independent of the code): at equal grip speed the two ensembles agree within
// 10%, whereas driving them at equal grip travel per time step (the 30 deg lattice has the
// smaller stable step, so a faster grip) makes 30 deg look stronger by the (v30/v60)^2 factor.
TEST(PeelEnsemble, FibreAngleChangesThePeelForceOnlyThroughTheGripSpeed) {
  double f_speed[2], f_travel[2], v_travel[2];
  const double angles[2] = {30.0, 60.0};
  for (int k = 0; k < 2; ++k) {
    auto c = peel_test::small_fibre_strip(angles[k]);
    c.seeds = {1, 2, 3};
    c.n_threads = 2;
    const PeelResult by_travel = run_peel(c); // default: l_crit / 50 per time step
    f_travel[k] = ensemble_force(by_travel);
    v_travel[k] = by_travel.runs[0].pull_velocity;
    c.pull_velocity = 650.0; // mm/s, the same for both angles
    f_speed[k] = ensemble_force(run_peel(c));
  }
  std::printf("equal speed 650 mm/s: 30 deg %.4e, 60 deg %.4e mN/mm (%.3fx); equal travel per "
              "step: 30 deg %.4e at %.0f mm/s, 60 deg %.4e at %.0f mm/s (%.3fx, (v30/v60)^2 = "
              "%.3f)\n",
              f_speed[0], f_speed[1], f_speed[0] / f_speed[1], f_travel[0], v_travel[0],
              f_travel[1], v_travel[1], f_travel[0] / f_travel[1],
              std::pow(v_travel[0] / v_travel[1], 2));
  EXPECT_NEAR(f_speed[0] / f_speed[1], 1.0, 0.10);
  EXPECT_NEAR(f_travel[0] / f_travel[1], std::pow(v_travel[0] / v_travel[1], 2), 0.05);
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
