/// @file test_fe_mpi.cc
/// @brief The FE gives the same answer on all ranks of MPI_COMM_WORLD as on one rank
/// (MPI_COMM_SELF): relative 1e-8 on every output column. ctest runs it with `mpirun -np 2`
/// (test continuum-fe-mpi-2-ranks); run on one rank it still checks that a
/// one-rank world equals a self communicator.

#include "mesowall/continuum/fe/fe_problem.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace mesowall::continuum;

namespace {

int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

/// Every column except timings agrees to `rel` relative to the column's largest magnitude;
/// force columns (which vanish for open ends) relative to the pressure force π r_in² P.
void expect_same_tables(const fe::FeRun& a, const fe::FeRun& b, double rel) {
  ASSERT_EQ(a.table.columns, b.table.columns);
  ASSERT_EQ(a.table.rows.size(), b.table.rows.size());
  EXPECT_EQ(a.n_dofs, b.n_dofs);
  double force_scale = 0;
  if (a.table.find("r_in_mm") >= 0 && a.table.columns[0] == "P_kPa")
    for (const auto& r : a.table.rows)
      force_scale =
          std::max(force_scale, M_PI * std::pow(r[a.table.find("r_in_mm")], 2) * std::abs(r[0]));
  for (std::size_t c = 0; c < a.table.columns.size(); ++c) {
    const std::string& name = a.table.columns[c];
    if (name == "step_seconds" || name == "newton_iterations")
      continue;
    double scale = name.find("force") != std::string::npos ? force_scale : 0.0;
    for (const auto& r : a.table.rows)
      scale = std::max(scale, std::abs(r[c]));
    for (std::size_t k = 0; k < a.table.rows.size(); ++k)
      EXPECT_NEAR(a.table.rows[k][c], b.table.rows[k][c], rel * scale) << name << " at row " << k;
  }
}

} // namespace

/// Closed four-fibre carotid (paper table 3) inflated at zero axial force and then pulled:
/// exercises the follower pressure, the global axial unknown and its r_in-dependent target.
TEST(FeMpi, ClosedTubeForceSweepSameOnAllRanksAsOnOne) {
  fe::FeTubeProblem pb;
  pb.material = GohParameters::four_fibre_tube_table3();
  pb.material.bulk_modulus = 1000 * pb.material.mu;
  pb.R = 0.191;
  pb.H = 0.065;
  pb.axial_mode = fe::AxialMode::force;
  pb.sweep = fe::TubeSweep::axial_force;
  pb.pressure_kPa = 10.0;
  pb.loads = {0.0, 5.0};
  pb.n_radial = 2;
  pb.n_circumferential = 8;
  pb.options.n_substeps = 2;
  const fe::FeRun many = fe::solve_tube(pb, MPI_COMM_WORLD);
  const fe::FeRun one = fe::solve_tube(pb, MPI_COMM_SELF);
  EXPECT_EQ(many.n_ranks, world_size());
  EXPECT_EQ(one.n_ranks, 1);
  std::printf("tube: %ld dofs, %d ranks: lambda_z %.10f, one rank %.10f\n", many.n_dofs,
              many.n_ranks, many.table.column("lambda_z").back(),
              one.table.column("lambda_z").back());
  expect_same_tables(many, one, 1e-8);
}

/// Open two-fibre tube (paper table 1, α = 40°) under pressure.
TEST(FeMpi, OpenTubePressureSweepSameOnAllRanksAsOnOne) {
  fe::FeTubeProblem pb;
  pb.material = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 40.0 * M_PI / 180.0);
  pb.material.bulk_modulus = 1000 * pb.material.mu;
  pb.loads = {2.0};
  pb.n_radial = 2;
  pb.n_circumferential = 8;
  const fe::FeRun many = fe::solve_tube(pb, MPI_COMM_WORLD);
  const fe::FeRun one = fe::solve_tube(pb, MPI_COMM_SELF);
  std::printf("tube: %ld dofs, %d ranks: lambda_theta %.10f, one rank %.10f\n", many.n_dofs,
              many.n_ranks, many.table.column("lambda_theta").back(),
              one.table.column("lambda_theta").back());
  expect_same_tables(many, one, 1e-8);
}

/// Sheet under equal edge forces (dead tractions).
TEST(FeMpi, SheetSameOnAllRanksAsOnOne) {
  fe::FeSheetProblem pb;
  pb.material = GohParameters::two_fibre_sheet(7.64, 996.6, 524.6, 30.0 * M_PI / 180.0);
  pb.forces_mN = {50.0};
  pb.n_cells = 2;
  pb.options.n_substeps = 2;
  const fe::FeRun many = fe::solve_sheet(pb, MPI_COMM_WORLD);
  const fe::FeRun one = fe::solve_sheet(pb, MPI_COMM_SELF);
  expect_same_tables(many, one, 1e-8);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
