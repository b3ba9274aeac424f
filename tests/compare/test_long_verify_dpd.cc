/// @file test_long_verify_dpd.cc
/// @brief The slow part of the DPD verification (ctest label "long"): every tube angle at the
/// paper's resolution and at 4x the particles (observed order printed), and the four-fibre
/// carotid tube (outer diameter <= 2 %, closed-vessel axial force within 5 % of its range).
/// References: GOH membrane (neo_hookean), Cauchy-Born membrane of the lattice (wlc_pow).
/// docs/dpd-quasi-static.md lists what passes and why the rest does not.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {

void check_tube(const std::string& name) {
  const Case c = load_case(name);
  const Model reference = dpd_reference(c);
  const auto [e0, e1] = tube_convergence(c, reference);
  EXPECT_LE(e0.lambda_theta, 0.01) << name << " (paper resolution)";
  EXPECT_LE(e0.lambda_z, 0.025) << name << " (paper resolution)";
  EXPECT_LE(e1.lambda_theta, 0.01) << name << " (4x particles)";
  EXPECT_LE(e1.lambda_z, 0.01) << name << " (4x particles)";
}

} // namespace

TEST(VerifyDpdTubeLong, Alpha30NeoHookean) {
  check_tube("tube_a30_neo_hookean");
}
TEST(VerifyDpdTubeLong, Alpha30WlcPow) {
  check_tube("tube_a30_wlc_pow");
}
TEST(VerifyDpdTubeLong, Alpha40NeoHookean) {
  check_tube("tube_a40_neo_hookean");
}
TEST(VerifyDpdTubeLong, Alpha40WlcPow) {
  check_tube("tube_a40_wlc_pow");
}
TEST(VerifyDpdTubeLong, Alpha50NeoHookean) {
  check_tube("tube_a50_neo_hookean");
}
TEST(VerifyDpdTubeLong, Alpha50WlcPow) {
  check_tube("tube_a50_wlc_pow");
}

// The table-1 tube with fibre dispersion kappa = 0.1 (DispersedFibreSprings) against the GOH
// membrane with the same kappa: the paper-resolution goals and an error that falls at 4x.
TEST(VerifyDpdTubeLong, Alpha30NeoHookeanDispersedConverges) {
  Case c = load_case("tube_a30_neo_hookean");
  c.fibres.kappa = 0.1;
  const auto [e0, e1] = tube_convergence(c, Model::membrane);
  EXPECT_LE(e0.lambda_theta, 0.01);
  EXPECT_LE(e0.lambda_z, 0.03);
  EXPECT_LT(e1.lambda_theta, 0.5 * e0.lambda_theta);
  EXPECT_LT(e1.lambda_z, 0.5 * e0.lambda_z);
}

// Four-fibre tube (table 3, neo_hookean matrix) against the GOH membrane: pressure-diameter at
// the three axial stretches and force-length at the four pressures.
TEST(VerifyDpdCarotidLong, AgainstGohMembrane) {
  for (const char* name :
       {"carotid_pd_lz164", "carotid_pd_lz173", "carotid_pd_lz181", "carotid_fl_p010",
        "carotid_fl_p060", "carotid_fl_p100", "carotid_fl_p140"}) {
    const Case c = load_case(name);
    const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, Model::membrane);
    const double ed = max_relative(dpd.table, ref.table, "outer_diameter_mm");
    std::vector<std::pair<std::string, double>> errors{{"outer_diameter_mm", ed}};
    EXPECT_LE(ed, 0.02) << name;
    if (c.loading.protocol == Protocol::pressure) {
      const double ef = max_of_range(dpd.table, ref.table, "axial_force_mN");
      errors.emplace_back("axial_force_mN (of range)", ef);
      EXPECT_LE(ef, 0.05) << name;
    } else {
      const double ez = max_relative(dpd.table, ref.table, "lambda_z");
      errors.emplace_back("lambda_z", ez);
      EXPECT_LE(ez, 0.02) << name;
      // The prescribed (closed-vessel) force as the middle section carries it.
      const double ef = max_of_range(dpd.table, ref.table, "axial_force_closed_mN");
      errors.emplace_back("axial_force_closed_mN (of range)", ef);
      EXPECT_LE(ef, 0.05) << name;
    }
    report(name, "membrane", dpd, errors);
  }
}
