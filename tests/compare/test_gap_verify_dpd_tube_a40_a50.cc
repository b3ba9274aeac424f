/// @file test_gap_verify_dpd_tube_a40_a50.cc
/// @brief The issue-4 goals for the table-1 tubes at alpha = 40 and 50 deg that are not met yet
/// (ctest label "gap", outside the default run). With the cases' curvature-difference stabiliser
/// (docs/dpd-engine.md "Matrix curvature difference") all four runs reach 20 kPa and the
/// neo_hookean tubes meet the paper-resolution goals (asserted in the default run,
/// test_verify_dpd_tube_a40_a50.cc). Not met (measured, README "Known gaps"): wlc_pow against its
/// Cauchy-Born membrane lambda_z 5.7 % / 4.5 % (alpha 40 / 50); at 4x the particles lambda_z
/// 2.7 % / 1.4 % (neo_hookean) and 11.3 % / 2.8 % (wlc_pow) against the 1 % goal.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {
Model reference_of(const Case& c) {
  return c.dpd.matrix_model == dpd::MatrixConfig::Model::neo_hookean ? Model::membrane
                                                                      : Model::cauchy_born;
}
void check(const std::string& name) {
  const Case c = load_case(name);
  const Errors e = tube_errors(c, reference_of(c));
  EXPECT_LE(e.lambda_theta, 0.01) << name;
  EXPECT_LE(e.lambda_z, 0.025) << name;
}
void check_4x(const std::string& name) {
  Case c = load_case(name);
  c.dpd.refinement = 1;
  const Errors e = tube_errors(c, reference_of(c));
  EXPECT_LE(e.lambda_theta, 0.01) << name;
  EXPECT_LE(e.lambda_z, 0.01) << name;
}
} // namespace

TEST(VerifyDpdTubeGap, Alpha40WlcPowAgainstCauchyBorn) {
  check("tube_a40_wlc_pow");
}
TEST(VerifyDpdTubeGap, Alpha50WlcPowAgainstCauchyBorn) {
  check("tube_a50_wlc_pow");
}
TEST(VerifyDpdTubeGap, Alpha40NeoHookeanAt4xParticles) {
  check_4x("tube_a40_neo_hookean");
}
TEST(VerifyDpdTubeGap, Alpha50NeoHookeanAt4xParticles) {
  check_4x("tube_a50_neo_hookean");
}
TEST(VerifyDpdTubeGap, Alpha40WlcPowAt4xParticles) {
  check_4x("tube_a40_wlc_pow");
}
TEST(VerifyDpdTubeGap, Alpha50WlcPowAt4xParticles) {
  check_4x("tube_a50_wlc_pow");
}
