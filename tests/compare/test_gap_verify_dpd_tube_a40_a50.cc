/// @file test_gap_verify_dpd_tube_a40_a50.cc
/// @brief The issue-4 goal for the table-1 tubes at alpha = 40 and 50 deg that is not met yet
/// (ctest label "gap", outside the default run): wlc_pow at alpha = 40 deg against its
/// Cauchy-Born membrane, lambda_z 3.3 % at the paper's resolution (goal 2.5 %; 1.5 % at 4x the
/// particles, goal 1 %: test_long_verify_dpd.cc). The neo_hookean tubes and wlc_pow at 50 deg
/// meet the goals (test_verify_dpd_tube_a40_a50.cc; README "Known gaps").

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

TEST(VerifyDpdTubeGap, Alpha40WlcPowAgainstCauchyBorn) {
  const Case c = load_case("tube_a40_wlc_pow");
  const Errors e = tube_errors(c, Model::cauchy_born);
  EXPECT_LE(e.lambda_theta, 0.01);
  EXPECT_LE(e.lambda_z, 0.025);
}
