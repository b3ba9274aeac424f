/// @file test_verify_dpd_dispersion.cc
/// @brief The DPD with GOH fibre dispersion (DispersedFibreSprings) against the continuum with the
/// same kappa: the table-1 tube at kappa = 0.1 (both matrices, paper resolution) within the goals
/// of the GOH membrane (neo_hookean) and of its Cauchy-Born membrane (wlc_pow), and a four-fibre
/// sheet at kappa = 0.2 within 1 % of the membrane. Dispersion changes the answer a lot here (the
/// tube membrane at 20 kPa: lambda_theta 1.64, lambda_z 0.51 at kappa = 0.1 against 1.96, 0.32 at
/// kappa = 0), so a model that ignored it could not pass. 4x the particles:
/// test_long_verify_dpd.cc. About 8 s CPU.

#include "verify_support.h"

#include <string>

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {

Case dispersed(const std::string& name, double kappa) {
  Case c = load_case(name);
  c.fibres.kappa = kappa;
  c.name = name + "_kappa";
  return c;
}

void check_tube(const std::string& name) {
  const Case c = dispersed(name, 0.1);
  const Model reference = dpd_reference(c);
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, reference);
  ASSERT_EQ(dpd.table.rows.size(), ref.table.rows.size()) << name << ": a load step failed";
  const double e_theta = max_relative(dpd.table, ref.table, "lambda_theta");
  const double e_z = max_relative(dpd.table, ref.table, "lambda_z");
  report(c.name, to_string(reference), dpd, {{"lambda_theta", e_theta}, {"lambda_z", e_z}});
  EXPECT_LE(e_theta, 0.01);
  EXPECT_LE(e_z, 0.03);
  // the dispersion matters: kappa = 0 is far from this answer
  const ModelResult plain = run_ok(load_case(name), Model::membrane);
  EXPECT_GT(max_relative(plain.table, ref.table, "lambda_z"), 0.2);
}

} // namespace

TEST(VerifyDpdDispersion, Table1TubeNeoHookeanWithinTheGoalsOfTheGohMembrane) {
  check_tube("tube_a30_neo_hookean");
}

TEST(VerifyDpdDispersion, Table1TubeWlcPowWithinTheGoalsOfItsCauchyBornMembrane) {
  check_tube("tube_a30_wlc_pow");
}

TEST(VerifyDpdDispersion, FourFibreSheetWithinOnePercentOfTheMembrane) {
  Case c = parse_case_string(R"(
set name = four_fibre_sheet_kappa
set models = dpd, membrane
subsection geometry
  set kind = sheet
  set length = 10 mm
  set width = 10 mm
  set thickness = 0.5 mm
end
subsection material
  set fibre layout = four_fibre
  set kappa = 0.2
  set mu0 = 7.64 kPa
  set alpha = 40 deg
  subsection diagonal fibres
    set k1 = 996.6 kPa
    set k2 = 5
  end
  subsection circumferential fibres
    set k1 = 300 kPa
    set k2 = 2
  end
  subsection axial fibres
    set k1 = 100 kPa
    set k2 = 1
  end
end
subsection dpd
  set matrix model = neo_hookean
  set l0 = 0.5 mm
end
subsection loading
  set protocol = edge_force
  set max load = 500 mN
  set steps = 5
end
)");
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, Model::membrane);
  ASSERT_EQ(dpd.table.rows.size(), ref.table.rows.size());
  const double ex = max_relative(dpd.table, ref.table, "lambda_x");
  const double ey = max_relative(dpd.table, ref.table, "lambda_y");
  report(c.name, "membrane", dpd, {{"lambda_x", ex}, {"lambda_y", ey}});
  EXPECT_LE(ex, 0.01);
  EXPECT_LE(ey, 0.01);
  Case plain = c;
  plain.fibres.kappa = 0.0;
  const ModelResult undispersed = run_ok(plain, Model::membrane);
  const double dx = max_relative(undispersed.table, ref.table, "lambda_x");
  std::cout << "[verify] kappa 0 against 0.2, membrane lambda_x: " << 100.0 * dx << " %\n";
  EXPECT_GT(dx, 5.0 * ex);
}
