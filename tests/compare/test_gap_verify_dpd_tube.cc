/// @file test_gap_verify_dpd_tube.cc
/// @brief The goal (conventions §7) of the table-1 tube at alpha = 30 deg that the DPD does not
/// meet yet at the paper's resolution: lambda_z <= 2.5 % (ctest label "gap": asserted at the
/// goal's tolerance, outside the default run so that CI stays green; `ctest -L gap` shows it).
/// The lambda_theta goal (<= 1 %) is met and asserted in the default run (test_verify_dpd.cc).
///
/// Measured (docs/dpd-quasi-static.md, "Accuracy of the table-1 tube"): neo_hookean vs GOH
/// membrane lambda_z 2.62 %, wlc_pow vs Cauchy-Born 3.7 % (7.8 % without the half coefficients
/// of the wlc_pow boundary springs). Cause: faceting of the 20-sided polygon, second order (0.68 % / 1.0 % at 4x the
/// particles): an axially homogeneous (infinite) DPD tube of the same lattice, which has no ends,
/// is off by -3.2 % / -5.8 % (-0.80 % / -1.46 % at 4x); the staggered rings tilt every triangle
/// out of the tangent plane, so its in-plane height picks up the radial offset
/// R (1 - cos(pi/n)), which stretches with lambda_theta ~ 2 instead of lambda_z ~ 0.3.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

// Tube, alpha = 30 deg, neo_hookean, 0-20 kPa, paper resolution (table 1: 520 particles).
TEST(VerifyDpdTube, Alpha30NeoHookeanLambdaZAgainstGohMembrane) {
  const Errors e = tube_errors(load_case("tube_a30_neo_hookean"), Model::membrane);
  EXPECT_LE(e.lambda_z, 0.025);
}

// Tube, alpha = 30 deg, wlc_pow, against the Cauchy-Born membrane of its lattice.
TEST(VerifyDpdTube, Alpha30WlcPowLambdaZAgainstCauchyBorn) {
  const Errors e = tube_errors(load_case("tube_a30_wlc_pow"), Model::cauchy_born);
  EXPECT_LE(e.lambda_z, 0.025);
}
