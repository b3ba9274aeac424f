/// @file test_verify_dpd_tube_a40_a50.cc
/// @brief Table-1 tubes at alpha = 40 and 50 deg, neo_hookean matrix, paper resolution, with the
/// cases' stabilising matrix bending (cases/tube_a40_neo_hookean.prm, tube_a50_neo_hookean.prm;
/// docs/dpd-engine.md "Matrix bending"): the DPD run reaches 20 kPa at every load step, and
/// lambda_theta is within the issue-4 goal of 1 % of the GOH membrane. The lambda_z goal
/// (2.5 %) is not met (about 5 %: the bending term's bias) and is asserted in
/// test_gap_verify_dpd_tube_a40_a50.cc (label gap). About 1.5 s CPU per case.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {
void check_runs_and_hoop(const std::string& name) {
  const Case c = load_case(name);
  ASSERT_GT(c.dpd.bending_stiffness, 0.0) << name << ": the case should enable matrix bending";
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, Model::membrane);
  // every load step converged: one row per step of the load path, the last at 20 kPa
  ASSERT_EQ(dpd.table.rows.size(), ref.table.rows.size()) << name;
  EXPECT_NEAR(column(dpd.table, "P_kPa").back(), 20.0, 1e-12) << name;
  const double e_theta = max_relative(dpd.table, ref.table, "lambda_theta");
  const double e_z = max_relative(dpd.table, ref.table, "lambda_z");
  report(name, "membrane", dpd, {{"lambda_theta", e_theta}, {"lambda_z", e_z}});
  EXPECT_LE(e_theta, 0.01) << name;
}
} // namespace

TEST(VerifyDpdTubeA40A50, Alpha40NeoHookeanRunsTo20kPaAndLambdaThetaWithin1Percent) {
  check_runs_and_hoop("tube_a40_neo_hookean");
}
TEST(VerifyDpdTubeA40A50, Alpha50NeoHookeanRunsTo20kPaAndLambdaThetaWithin1Percent) {
  check_runs_and_hoop("tube_a50_neo_hookean");
}
