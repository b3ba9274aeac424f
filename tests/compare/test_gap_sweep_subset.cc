/// @file test_gap_sweep_subset.cc
/// @brief The fixed 20-case subset of the verification sweep (seed 1, cases 1-20), run with the
/// defaults: every case converges or stops at a named physical limit, every DPD error falls from
/// the paper's resolution to 4x, the goals of docs/verification-sweep.md hold (95th percentile:
/// DPD lambda_theta <= 1 %, lambda_z <= 3 % at the paper's resolution, both <= 1 % at 4x; FE
/// <= 0.5 % of the thick wall on every tube). Label gap: the goals are not met yet
/// (docs/verification-sweep.md, "Results").

#include "mesowall/compare/sweep.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace mesowall::compare;

TEST(SweepSubset, TwentyCasesConvergeAndMeetTheGoals) {
  SweepOptions o;
  o.n_cases = 20;
  o.seed = 1;
  o.n_threads = 2;
  o.out_dir = (std::filesystem::temp_directory_path() / "mesowall_sweep_subset").string();
  const SweepResult r = run_sweep(o);
  std::cout << sweep_report(r);
  const SweepGoals g;
  EXPECT_EQ(r.n_failed, 0);
  EXPECT_EQ(r.n_not_falling, 0);
  EXPECT_LE(r.err[0].p95, g.err_theta);
  EXPECT_LE(r.err[1].p95, g.err_z);
  EXPECT_LE(r.err_fine[0].p95, g.err_fine);
  EXPECT_LE(r.err_fine[1].p95, g.err_fine);
  EXPECT_EQ(r.n_fe_over, 0);
  for (const auto& c : r.cases)
    EXPECT_TRUE(c.status != "failed") << c.sample.name << ": " << c.cause;
}
