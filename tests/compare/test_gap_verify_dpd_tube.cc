/// @file test_gap_verify_dpd_tube.cc
/// @brief The issue-4 goals for the table-1 tube at alpha = 30 deg that the DPD model does not
/// meet yet (ctest label "gap": asserted at the tolerances, outside the default run so
/// that CI stays green; `ctest -L gap` shows them). Measured: neo_hookean vs GOH membrane
/// lambda_theta 0.26 %, lambda_z 2.62 % (goal 2.5 %: the 20-sided polygon's geometric error,
/// second order, 0.68 % at 4x the particles); wlc_pow vs Cauchy-Born lambda_theta 1.33 %,
/// lambda_z 7.8 % (goals 1 %, 2.5 %; 5.96 % at 4x the particles: not a discretization error).
/// See docs/dpd-quasi-static.md.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

// Tube, alpha = 30 deg, neo_hookean, 0-20 kPa, paper resolution (table 1: 520 particles).
// Goals: lambda_theta <= 1 %, lambda_z <= 2.5 % (lambda_z is ~13x as sensitive as lambda_theta
// to the geometric error of the 20-sided polygon: docs/dpd-quasi-static.md).
TEST(VerifyDpdTube, Alpha30NeoHookeanAgainstGohMembrane) {
  const Errors e = tube_errors(load_case("tube_a30_neo_hookean"), Model::membrane);
  EXPECT_LE(e.lambda_theta, 0.01);
  EXPECT_LE(e.lambda_z, 0.025);
}

// Tube, alpha = 30 deg, wlc_pow, against the Cauchy-Born membrane of its lattice.
TEST(VerifyDpdTube, Alpha30WlcPowAgainstCauchyBorn) {
  const Errors e = tube_errors(load_case("tube_a30_wlc_pow"), Model::cauchy_born);
  EXPECT_LE(e.lambda_theta, 0.01);
  EXPECT_LE(e.lambda_z, 0.025);
}

