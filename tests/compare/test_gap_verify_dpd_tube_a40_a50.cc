/// @file test_gap_verify_dpd_tube_a40_a50.cc
/// @brief The issue-4 goals for the table-1 tubes at alpha = 40 and 50 deg (ctest label "gap":
/// not met yet, outside the default run). With the cases' stabilising matrix bending (5 mN*mm,
/// docs/dpd-engine.md "Matrix bending") all four runs reach 20 kPa, but lambda_z is biased by
/// the bending term by about 4-5 % (neo_hookean vs GOH membrane: alpha 40 lambda_theta 0.23 %,
/// lambda_z 5.2 %; alpha 50 see docs/dpd-quasi-static.md); without the term the runs stop at
/// 0.2-6 kPa (the compressed matrix buckles out of plane between the fibre particles).
/// Asserted at the tolerances: lambda_theta <= 1 %, lambda_z <= 2.5 % (paper resolution).

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {
void check(const std::string& name) {
  const Case c = load_case(name);
  const Model reference = c.dpd.matrix_model == dpd::MatrixConfig::Model::neo_hookean
                              ? Model::membrane
                              : Model::cauchy_born;
  const Errors e = tube_errors(c, reference);
  EXPECT_LE(e.lambda_theta, 0.01) << name;
  EXPECT_LE(e.lambda_z, 0.025) << name;
}
} // namespace

TEST(VerifyDpdTubeGap, Alpha40NeoHookeanAgainstGohMembrane) {
  check("tube_a40_neo_hookean");
}
TEST(VerifyDpdTubeGap, Alpha50NeoHookeanAgainstGohMembrane) {
  check("tube_a50_neo_hookean");
}
TEST(VerifyDpdTubeGap, Alpha40WlcPowAgainstCauchyBorn) {
  check("tube_a40_wlc_pow");
}
TEST(VerifyDpdTubeGap, Alpha50WlcPowAgainstCauchyBorn) {
  check("tube_a50_wlc_pow");
}
