// The FE's default bulk modulus: K / mu0 = 1e3 sigma / mu0 within [1e5, 1e8], sigma the wall's
// nominal stress at the last load (Case::fe_bulk_ratio). The FE's volumetric strain, and so its
// error against the incompressible thick wall, scales as sigma / K: a fixed K / mu0 left a thin,
// stiff, highly loaded tube 1.07 % off the thick wall in outer diameter (independent of the FE
// mesh); the stress-sized default brings it under 0.05 %.
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace mesowall::compare;

namespace {

/// A thin (R/H 44), stiff two-fibre tube at alpha = 82 deg with dispersion, pressurised to
/// 2.6 MPa: the hoop stress reaches ~5000 mu0.
std::string stiff_thin_tube(const std::string& extra = "") {
  return R"(set name = stiff_thin_tube
set models = thickwall, fe
subsection geometry
  set kind = tube
  set radius = 1.82255 mm
  set length = 5.46764 mm
  set thickness = 0.0414906 mm
end
subsection material
  set mu0 = 22.231 kPa
  set alpha = 82.4008 deg
  set kappa = 0.249383
  subsection diagonal fibres
    set k1 = 978.721 kPa
    set k2 = 32.7406
  end
end
subsection loading
  set protocol = pressure
  set max load = 2606.27 kPa
  set steps = 5
end
subsection comparison
  set reference = thickwall
end
)" + extra;
}

/// `text` with its first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto k = text.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return k == std::string::npos ? text : text.replace(k, from.size(), to);
}

double column_max_relative(const mesowall::Table& a, const mesowall::Table& b,
                           const std::string& name) {
  const int ia = a.find(name), ib = b.find(name);
  EXPECT_GE(ia, 0);
  EXPECT_GE(ib, 0);
  EXPECT_EQ(a.rows.size(), b.rows.size());
  double e = 0.0;
  for (std::size_t k = 0; k < std::min(a.rows.size(), b.rows.size()); ++k)
    e = std::max(e, std::abs(a.rows[k][ia] / b.rows[k][ib] - 1.0));
  return e;
}

} // namespace

TEST(FeBulkDefault, FollowsTheNominalWallStressWithinItsBounds) {
  // tube under pressure: sigma = P R / H
  const Case hard = parse_case_string(stiff_thin_tube(), "hard.prm");
  const double sigma = 2606.27 * 1.82255 / 0.0414906;
  EXPECT_NEAR(hard.nominal_wall_stress(), sigma, 1e-9 * sigma);
  EXPECT_NEAR(hard.fe_bulk_ratio(), 1e3 * sigma / 22.231, 1e-6 * 1e3 * sigma / 22.231);
  EXPECT_NEAR(hard.goh_parameters().bulk_modulus, 1e3 * sigma, 1e-6 * 1e3 * sigma);
  // a soft load stays at the floor 1e5
  const Case soft =
      parse_case_string(replaced(stiff_thin_tube(), "2606.27 kPa", "0.1 kPa"), "soft.prm");
  EXPECT_DOUBLE_EQ(soft.fe_bulk_ratio(), 1e5);
  // an extreme load stops at the ceiling 1e8
  const Case extreme =
      parse_case_string(replaced(stiff_thin_tube(), "2606.27 kPa", "1e6 kPa"), "extreme.prm");
  EXPECT_DOUBLE_EQ(extreme.fe_bulk_ratio(), 1e8);
  // the case's own value wins
  const Case set = parse_case_string(
      stiff_thin_tube("subsection continuum\n  set fe bulk ratio = 1000\nend\n"), "set.prm");
  EXPECT_DOUBLE_EQ(set.fe_bulk_ratio(), 1000.0);
  // end-ring force: N / (2 pi R H) when it exceeds the fixed pressure's hoop stress
  const Case axial = parse_case_string(
      replaced(replaced(stiff_thin_tube(), "set protocol = pressure",
                        "set protocol = axial_force\n  set fixed pressure = 1 kPa"),
               "2606.27 kPa", "500 mN"),
      "axial.prm");
  EXPECT_NEAR(axial.nominal_wall_stress(), 500.0 / (2.0 * M_PI * 1.82255 * 0.0414906), 1e-6);
}

TEST(FeBulkDefault, StiffThinTubeMatchesTheThickWallWithTheDefault) {
  const Case c = parse_case_string(stiff_thin_tube(), "stiff_thin_tube.prm");
  const ModelResult tw = run_model(c, Model::thickwall);
  const ModelResult fe = run_model(c, Model::fe);
  ASSERT_TRUE(tw.ok()) << tw.message;
  ASSERT_TRUE(fe.ok()) << fe.message;
  const double od = column_max_relative(fe.table, tw.table, "outer_diameter_mm");
  const double lz = column_max_relative(fe.table, tw.table, "lambda_z");
  std::cout << "[fe bulk] K/mu0 " << c.fe_bulk_ratio() << ": OD " << 100 * od << " %, lambda_z "
            << 100 * lz << " %" << std::endl;
  EXPECT_LT(od, 5e-4); // 0.021 % expected from the 1/K scaling
  EXPECT_LT(lz, 5e-4);
  // the same tube at the former fixed default is off by more than the goal of 0.5 %
  const Case fixed = parse_case_string(
      stiff_thin_tube("subsection continuum\n  set fe bulk ratio = 1e5\nend\n"), "fixed.prm");
  const ModelResult fe_fixed = run_model(fixed, Model::fe);
  ASSERT_TRUE(fe_fixed.ok()) << fe_fixed.message;
  EXPECT_GT(column_max_relative(fe_fixed.table, tw.table, "outer_diameter_mm"), 5e-3);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
