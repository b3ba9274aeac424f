/// @file test_verify_dpd.cc
/// @brief Verification of the DPD quasi-static runs on the paper's cases (conventions §7):
/// DPD against the GOH membrane (neo_hookean matrix, whose Cauchy-Born membrane is the GOH one)
/// and against the Cauchy-Born membrane of its own lattice (wlc_pow), at the paper's resolutions.
/// The references are independent computations (the continuum membrane equations with the GOH
/// law or with the lattice's homogenized law), never the DPD code. The fast checks are here; the
/// alpha = 40/50 deg tubes, the 4x-particle tubes and the four-fibre tubes are in
/// test_long_verify_dpd.cc. docs/dpd-quasi-static.md gives the measured figures.

#include "verify_support.h"

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

// Tube, alpha = 30 deg, paper resolution (520 particles), 0-20 kPa: lambda_theta <= 1 % against
// the GOH membrane (neo_hookean) and against the Cauchy-Born membrane of the lattice (wlc_pow).
// Measured 0.26 % and 0.20 %. The lambda_z goal (2.5 %) is not met at this resolution (faceting
// of the 20-gon: 2.62 % and 3.7 %); it is in test_gap_verify_dpd_tube.cc (ctest label "gap").
TEST(VerifyDpdTube, Alpha30LambdaThetaBothMatrices) {
  const Errors n = tube_errors(load_case("tube_a30_neo_hookean"), Model::membrane);
  EXPECT_LE(n.lambda_theta, 0.01);
  const Errors w = tube_errors(load_case("tube_a30_wlc_pow"), Model::cauchy_born);
  EXPECT_LE(w.lambda_theta, 0.01);
}

// Sheets, each alpha: max relative difference in lambda_x, lambda_y <= 2 % up to 100 mN.
TEST(VerifyDpdSheet, EachAlphaBothMatrices) {
  for (const char* name : {"sheet_a30_neo_hookean", "sheet_a40_neo_hookean", "sheet_a30_wlc_pow",
                           "sheet_a40_wlc_pow"}) {
    const Case c = load_case(name);
    const Model reference = dpd_reference(c);
    const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, reference);
    const double ex = max_relative(dpd.table, ref.table, "lambda_x");
    const double ey = max_relative(dpd.table, ref.table, "lambda_y");
    report(name, to_string(reference), dpd, {{"lambda_x", ex}, {"lambda_y", ey}});
    EXPECT_LE(ex, 0.02) << name;
    EXPECT_LE(ey, 0.02) << name;
  }
}

// Four-fibre carotid force-length at 60 mmHg (paper fig. 5c, table 3, neo_hookean
// matrix) against the GOH membrane, on the first force step (0 and 2 mN after the pressure
// preload at zero axial force, in 2 preload steps instead of the case's 4 to keep the default
// run fast): the zero-force state after the preload is where the end-force control used to run
// out of corrections (the middle-section force is known only to the Newton residual, ~2e-8 mN;
// the relative tolerance alone asked for 6e-9 mN at F = 0; 100 mmHg failed the same way). The
// whole 0-18 mN paths of all four pressures (100 mmHg included, ~4x the CPU time of this check)
// are checked in test_long_verify_dpd.cc. Goals (conventions §7): outer diameter <= 2 %,
// axial force within 5 % of its range; lambda_z (the f-l curve itself) <= 2 %.
TEST(VerifyDpdCarotid, ForceLengthAt60mmHgFirstStepAgainstGohMembrane) {
  for (const char* name : {"carotid_fl_p060"}) {
    Case c = load_case(name);
    ASSERT_EQ(c.loading.protocol, Protocol::axial_force) << name;
    c.loading.max_load = 2.0; // mN
    c.loading.n_steps = 1;
    c.loading.n_preload_steps = 2;
    const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, Model::membrane);
    ASSERT_EQ(dpd.table.rows.size(), 2u) << name;
    const double ed = max_relative(dpd.table, ref.table, "outer_diameter_mm");
    const double ez = max_relative(dpd.table, ref.table, "lambda_z");
    const double ef = max_of_range(dpd.table, ref.table, "axial_force_closed_mN");
    report(name, "membrane (0-2 mN)", dpd,
           {{"outer_diameter_mm", ed}, {"lambda_z", ez}, {"axial_force_closed_mN (of range)", ef}});
    EXPECT_LE(ed, 0.02) << name;
    EXPECT_LE(ez, 0.02) << name;
    EXPECT_LE(ef, 0.05) << name;
  }
}
