/// @file test_long_binding_raise.cc
/// @brief The stiff sweep sheet 0006 (wlc_pow, k1 = 735 mu0, k2 = 303, 620 N at 1:0.5, at its
/// fibre limit) at 4x the paper's particles, with the defaults: with the binding held at
/// k_mf = 1e4 mu0 H its first load step does not converge (the fibres slide far against the
/// matrix within it); the run raises the default binding after that failure and after every
/// step that slides by more than 1 % of the edge, converges to the last load and is within 0.1 %
/// (lambda_x) and 0.5 % (lambda_y) of the Cauchy-Born membrane, against 3 % in lambda_y at the
/// paper's resolution: the error falls under refinement. Label long: about 2 minutes.

#include "verify_support.h"

#include <string>

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

TEST(VerifyDpdBindingLong, StiffSheetConvergesAtFourTimesTheParticlesWithTheRaisedBinding) {
  const Case c = parse_case_string(stiff_sweep_sheet(1), "sweep_0006_r1.prm");
  const ModelResult dpd = run_model(c, Model::dpd);
  const ModelResult ref = run_model(c, Model::cauchy_born);
  ASSERT_TRUE(dpd.ok()) << dpd.message;
  ASSERT_TRUE(ref.ok()) << ref.message;
  const double ex = max_relative(dpd.table, ref.table, "lambda_x");
  const double ey = max_relative(dpd.table, ref.table, "lambda_y");
  std::cout << "[binding 4x] k_mf " << dpd.binding_stiffness << " mN/mm after "
            << dpd.binding_raises << " raises; lambda_x " << 100 * ex << " %, lambda_y " << 100 * ey
            << " %" << std::endl;
  EXPECT_GT(dpd.binding_raises, 0);
  EXPECT_LE(dpd.binding_slip_ratio, 0.01 * (1 + 1e-9));
  EXPECT_LT(ex, 1e-3);
  EXPECT_LT(ey, 5e-3);
}
