// Reproducible dynamics: runs with the same seed are bitwise identical, other seeds differ, and the
// result does not depend on the number of threads (dynamics with DPD random forces on).
#include "test_peel_support.h"

#include <gtest/gtest.h>

using namespace mesowall::dpd;

namespace {
PeelConfig noisy_strip() {
  auto c = peel_test::small_matrix_strip();
  c.end_displacement = 0.45; // through the first rows of bonds
  c.temperature_kBT = 1e-9;  // DPD random forces on (mJ)
  return c;
}
} // namespace

TEST(DynamicsDeterminism, SameSeedGivesBitwiseIdenticalRuns) {
  const auto c = noisy_strip();
  const PeelRun a = run_peel_seed(c, 21), b = run_peel_seed(c, 21);
  ASSERT_EQ(a.table.rows.size(), b.table.rows.size());
  EXPECT_TRUE(a.table.rows == b.table.rows); // exact double equality, every column
  EXPECT_GT(a.n_broken, 0);
  EXPECT_GT(std::abs(a.audit.random_work), 0.0);
}

TEST(DynamicsDeterminism, DifferentSeedsDiffer) {
  const auto c = noisy_strip();
  const PeelRun a = run_peel_seed(c, 21), b = run_peel_seed(c, 22);
  EXPECT_FALSE(a.table.rows == b.table.rows);
  EXPECT_NE(a.audit.broken, b.audit.broken);
}

TEST(DynamicsDeterminism, ResultIsIndependentOfTheNumberOfThreads) {
  auto c = noisy_strip();
  c.n_pair_threads = 1;
  const PeelRun a = run_peel_seed(c, 23);
  c.n_pair_threads = 2;
  const PeelRun b = run_peel_seed(c, 23);
  EXPECT_TRUE(a.table.rows == b.table.rows);
}
