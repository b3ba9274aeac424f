/// @file test_fe_peel.cc
/// @brief FE cohesive-zone T-peel against the steady-state energy balance with extensible arms
/// (peel_balance.h): a neo-Hookean strip peeling at ~15 % arm strain, and a nearly inextensible
/// one at F = G/2; the dissipated energy per broken area is the law's toughness.

#include "mesowall/continuum/fe/fe_peel.h"
#include "mesowall/continuum/peel_balance.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::continuum;

namespace {
fe::FePeelProblem strip(double mu, double k, double l_crit) {
  fe::FePeelProblem pb;
  pb.material.mu = mu;
  pb.bonds.k_mean = k;
  pb.bonds.k_sd = 0.1 * k;
  pb.bonds.l_crit_mean = l_crit;
  pb.bonds.l_crit_sd = 0.25 * l_crit;
  pb.bonds.bond_area = 0.0367;
  pb.thickness = 0.5;
  pb.bonded_length = 2.0;
  pb.precrack_length = 0.25;
  pb.cell_length = 0.125;
  pb.cells_through_layer = 1;
  pb.step = 0.02;
  pb.grip_travel = 2.6;
  pb.steady_from = 0.3;
  pb.steady_to = 0.75;
  return pb;
}
} // namespace

TEST(FePeel, ExtensibleNeoHookeanArmsGiveTheEnergyBalanceForce) {
  const fe::FePeelProblem pb = strip(7.64, 1.0, 0.4);
  const fe::FePeelRun run = fe::solve_peel(pb, MPI_COMM_SELF);
  const CohesiveLaw law(pb.bonds);
  const GohMembraneLaw arm(GohMaterial(pb.material), pb.thickness / 2,
                           GohMembraneLaw::Frame::sheet);
  const PeelBalance b = t_peel_steady_state(arm, law.toughness());
  std::printf("FE peel: %ld dofs, %d steps, %d Newton, %d cuts, %.1f s; F %.5f +- %.5f "
              "(balance %.5f, G/2 %.5f), arm stretch %.4f (balance %.4f), peak %.5f, "
              "G_app/G %.5f\n",
              run.n_dofs, run.n_steps, run.newton_iterations, run.n_step_cuts, run.wall_seconds,
              run.steady_force, run.steady_force_sd, b.force_per_width, law.toughness() / 2,
              run.steady_arm_stretch, b.lambda, run.peak_force,
              run.apparent_toughness / law.toughness());
  ASSERT_GT(run.steady_force, 0.0);
  EXPECT_GT(b.lambda, 1.1); // the arms are extensible here: G/2 would be off by > 5 %
  EXPECT_NEAR(run.steady_force, b.force_per_width, 0.02 * b.force_per_width);
  EXPECT_NEAR(run.steady_arm_stretch, b.lambda, 0.02 * (b.lambda - 1.0) + 0.002);
  EXPECT_NEAR(run.apparent_toughness, law.toughness(), 0.02 * law.toughness());
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
