/// @file test_thick_wall_vs_membrane.cc
/// @brief The thin-wall membrane is the H/R → 0 limit of the exact thick wall: agreement within
/// 1% at H/R = 0.01 and a difference of first order in H/R.

#include "mesowall/continuum/membrane.h"
#include "mesowall/continuum/thick_wall.h"

#include "convergence_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;

struct Difference {
  double lambda_theta, lambda_z, outer_diameter;
};

/// Relative membrane − thick-wall differences for the open tube of table 1 at the pressure that
/// gives the same hoop load P R / H as 10 kPa on the table-1 tube.
Difference open_tube_difference(double alpha_deg, double h_over_r) {
  const GohMaterial m(GohParameters::two_fibre_tube(7.64, 996.6, 524.6, alpha_deg * pi / 180.0));
  const double R = 4.745, H = h_over_r * R, P = 10.0 * h_over_r / (0.43 / 4.745);
  const GohMembraneLaw law(m, H, GohMembraneLaw::Frame::tube);
  const TubeState a = solve_tube_open(law, R, H, P);
  const TubeState b = ThickWallTube(m, R, H).solve_open(P);
  return {std::abs(a.lambda_theta / b.lambda_theta - 1.0), std::abs(a.lambda_z / b.lambda_z - 1.0),
          std::abs(a.outer_diameter / b.outer_diameter - 1.0)};
}

} // namespace

TEST(ThickWallVsMembrane, AgreeWithinOnePercentAtHOverR001) {
  for (double alpha : {30.0, 40.0, 50.0}) {
    const Difference d = open_tube_difference(alpha, 0.01);
    EXPECT_LT(d.lambda_theta, 0.01) << alpha;
    EXPECT_LT(d.lambda_z, 0.01) << alpha;
    EXPECT_LT(d.outer_diameter, 0.01) << alpha;
    std::printf("alpha %2.0f H/R 0.01: relative differences lambda_theta %.2e lambda_z %.2e "
                "OD %.2e\n",
                alpha, d.lambda_theta, d.lambda_z, d.outer_diameter);
  }
}

TEST(ThickWallVsMembrane, DifferenceIsFirstOrderInHOverR) {
  const std::vector<double> hr{0.0025, 0.005, 0.01, 0.02, 0.04};
  for (double alpha : {30.0, 50.0}) {
    std::vector<double> dt, dz;
    for (double x : hr) {
      const Difference d = open_tube_difference(alpha, x);
      dt.push_back(d.lambda_theta);
      dz.push_back(d.lambda_z);
    }
    const double st = test::fitted_order(hr, dt), sz = test::fitted_order(hr, dz);
    std::printf("alpha %2.0f: observed order of the membrane error in lambda_theta %.3f, "
                "lambda_z %.3f\n",
                alpha, st, sz);
    EXPECT_NEAR(st, 1.0, 0.15) << alpha;
    EXPECT_NEAR(sz, 1.0, 0.15) << alpha;
  }
}

TEST(ThickWallVsMembrane, PrescribedStretchFourFibreAgreesAtThinWall) {
  const GohMaterial m(GohParameters::four_fibre_tube_table3());
  const double R = 0.191, H = 0.01 * R, P = 100.0 * 0.133322 * (H / 0.065);
  const GohMembraneLaw law(m, H, GohMembraneLaw::Frame::tube);
  const TubeState a = solve_tube_stretch(law, R, H, 1.73, P);
  const TubeState b = ThickWallTube(m, R, H).solve_stretch(1.73, P);
  EXPECT_NEAR(a.lambda_theta / b.lambda_theta, 1.0, 0.01);
  EXPECT_NEAR(a.axial_force_closed / b.axial_force_closed, 1.0, 0.01);
}
