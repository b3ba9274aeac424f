/// @file test_verify_dpd_tube_a40_a50.cc
/// @brief Table-1 tubes at alpha = 40 and 50 deg, paper resolution, with the default matrix
/// curvature-difference stabiliser and the default fibre rows at their lattice positions, each
/// fibre cut at the end planes (cases/tube_a40_*.prm, tube_a50_*.prm; docs/dpd-engine.md "Matrix
/// curvature difference", docs/meshes.md "Fibre end rows"): the DPD run reaches 20 kPa at every
/// load step, lambda_theta within 1 % and lambda_z within 2.5 % of the GOH membrane (neo_hookean)
/// or of its Cauchy-Born membrane (wlc_pow), both angles: the goals of conventions §7 at the
/// paper's resolution. And the stabiliser is bias-free: on the alpha = 30 deg tube, which is stable
/// without it, the default stabiliser changes neither stretch by more than 0.1 % (the hinge bending
/// term of 5 mN*mm moved lambda_z by -27 %). 4x the particles: test_long_verify_dpd.cc. About 2 s
/// CPU per case.

#include "verify_support.h"

#include "mesowall/dpd/mesh/tube.h"
#include "mesowall/dpd/scene_builder.h"

#include <mesowall/dpd/scene_builder.h>

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {
void check_against_reference(const std::string& name) {
  const Case c = load_case(name);
  const Model reference = dpd_reference(c);
  ASSERT_GT(dpd::select_terms(c.to_scene_config()).curvature_difference_stiffness, 0.0)
      << name << ": the default should enable the curvature-difference stabiliser";
  EXPECT_EQ(c.fibres.end_rows, dpd::FibreConfig::EndRows::cut) << name;
  ASSERT_EQ(c.matrix.bending_stiffness, 0.0) << name << ": no hinge bending (it biases lambda_z)";
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, reference);
  // every load step converged: one row per step of the load path, the last at 20 kPa
  ASSERT_EQ(dpd.table.rows.size(), ref.table.rows.size()) << name;
  EXPECT_NEAR(column(dpd.table, "P_kPa").back(), 20.0, 1e-12) << name;
  const double e_theta = max_relative(dpd.table, ref.table, "lambda_theta");
  const double e_z = max_relative(dpd.table, ref.table, "lambda_z");
  report(name, to_string(reference), dpd, {{"lambda_theta", e_theta}, {"lambda_z", e_z}});
  EXPECT_LE(e_theta, 0.01) << name;
  EXPECT_LE(e_z, 0.025) << name;
}
} // namespace

TEST(VerifyDpdTubeA40A50, Alpha40NeoHookeanWithinTheGoalsOfTheGohMembrane) {
  check_against_reference("tube_a40_neo_hookean");
}
TEST(VerifyDpdTubeA40A50, Alpha50NeoHookeanWithinTheGoalsOfTheGohMembrane) {
  check_against_reference("tube_a50_neo_hookean");
}

TEST(VerifyDpdTubeA40A50, Alpha40WlcPowWithinTheGoalsOfItsCauchyBornMembrane) {
  check_against_reference("tube_a40_wlc_pow");
}
TEST(VerifyDpdTubeA40A50, Alpha50WlcPowWithinTheGoalsOfItsCauchyBornMembrane) {
  check_against_reference("tube_a50_wlc_pow");
}

TEST(VerifyDpdTubeA40A50, StabiliserLeavesTheStableAlpha30TubeUnchanged) {
  // the alpha = 30 deg tube's fibre particles sit on matrix nodes: the default adds no
  // stabiliser there; set explicitly at its default size, it must not move the answer
  const Case plain = load_case("tube_a30_neo_hookean");
  const auto config = plain.to_scene_config();
  EXPECT_FALSE(dpd::fibres_between_matrix_nodes(dpd::make_tube(config.geometry, config.fibres)));
  EXPECT_TRUE(dpd::fibres_between_matrix_nodes([] {
    const auto c = load_case("tube_a40_neo_hookean").to_scene_config();
    return dpd::make_tube(c.geometry, c.fibres);
  }()));
  Case stabilised = plain;
  stabilised.matrix.curvature_difference_stiffness =
      dpd::default_curvature_difference_stiffness(plain.to_scene_config());
  ASSERT_GT(stabilised.matrix.curvature_difference_stiffness, 0.0);
  const ModelResult a = run_ok(plain, Model::dpd), b = run_ok(stabilised, Model::dpd);
  const double d_theta = max_relative(b.table, a.table, "lambda_theta");
  const double d_z = max_relative(b.table, a.table, "lambda_z");
  report("tube_a30_neo_hookean + stabiliser", "same tube without", b,
         {{"lambda_theta", d_theta}, {"lambda_z", d_z}});
  EXPECT_LE(d_theta, 1e-3);
  EXPECT_LE(d_z, 1e-3);
}
