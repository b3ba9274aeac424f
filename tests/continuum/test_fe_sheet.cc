/// @file test_fe_sheet.cc
/// @brief FE sheet under equal edge forces against the exact membrane sheet (homogeneous state).

#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/membrane.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace mesowall::continuum;

namespace {

/// Two-fibre sheet of paper table 2 / fig. 4 (α from the y axis), F = 0 ... 100 mN.
void check_sheet(double alpha_deg, double tolerance, double x_share = 1.0, double y_share = 1.0) {
  const GohParameters p =
      GohParameters::two_fibre_sheet(7.64, 996.6, 524.6, alpha_deg * M_PI / 180.0);
  fe::FeSheetProblem pb;
  pb.material = p;
  pb.Lx = pb.Ly = 10.0;
  pb.H = 0.5;
  pb.forces_mN = {25.0, 50.0, 100.0};
  pb.n_cells = 2;
  pb.options.n_substeps = 2;
  pb.x_share = x_share;
  pb.y_share = y_share;
  const fe::FeRun run = fe::solve_sheet(pb, MPI_COMM_WORLD);
  const GohMembraneLaw law(GohMaterial(p), pb.H, GohMembraneLaw::Frame::sheet);
  const auto lx = run.table.column("lambda_x"), ly = run.table.column("lambda_y"),
             h = run.table.column("thickness_mm");
  for (std::size_t k = 0; k < pb.forces_mN.size(); ++k) {
    const SheetState m =
        solve_sheet(law, pb.Lx, pb.Ly, pb.H, pb.forces_mN[k], nullptr, x_share, y_share);
    std::printf("F = %6.1f mN: FE lx %.6f ly %.6f h %.6f | membrane lx %.6f ly %.6f h %.6f "
                "(%d Newton)\n",
                pb.forces_mN[k], lx[k], ly[k], h[k], m.lambda_x, m.lambda_y, m.thickness,
                run.newton_iterations[k]);
    EXPECT_NEAR(lx[k] / m.lambda_x, 1.0, tolerance);
    EXPECT_NEAR(ly[k] / m.lambda_y, 1.0, tolerance);
    EXPECT_NEAR(h[k] / m.thickness, 1.0, 10 * tolerance);
  }
  // The load is not trivial: the sheet deforms by more than 5 % (fibres near y stiffen that
  // direction, so x stretches and y contracts under equal edge forces).
  EXPECT_GT(std::max(lx.back(), ly.back()), 1.05);
  EXPECT_LT(std::min(lx.back(), ly.back()), 0.95);
}

} // namespace

TEST(FeSheet, EqualEdgeForcesMatchMembraneSheetAlpha30) {
  check_sheet(30.0, 1e-3);
}
TEST(FeSheet, EqualEdgeForcesMatchMembraneSheetAlpha40) {
  check_sheet(40.0, 1e-3);
}
TEST(FeSheet, UnequalEdgeForcesMatchMembraneSheet) {
  check_sheet(40.0, 1e-3, 1.0, 0.5);
  check_sheet(40.0, 1e-3, 0.5, 1.0);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
