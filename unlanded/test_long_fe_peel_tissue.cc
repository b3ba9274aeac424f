/// @file test_long_fe_peel_tissue.cc
/// @brief The FE cohesive-zone reference of the media peel cases (cases/peel_tissue_*.prm:
/// table-4 media, fibres at 30 / 60 deg from the peel direction, interface derived from Sommer et
/// al. 2008): mesh convergence of the steady force and the initiation peak at three levels, the
/// finest steady force against the extensible-arm energy balance, the effect of a viscous
/// regularisation; writes results/fe_peel/<case>_r<level>.csv (the curves of the comparison plot).

#include "mesowall/common/table.h"
#include "mesowall/continuum/fe/fe_peel.h"
#include "mesowall/continuum/peel_balance.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace mesowall::continuum;

namespace {
constexpr double pi = 3.14159265358979323846;

struct TissueCase {
  const char* name;
  double alpha_deg, k, k_sd, l, l_sd;
};
// The interface entries of cases/peel_tissue_circ.prm and peel_tissue_axial.prm.
const TissueCase circ{"peel_tissue_circ", 30.0, 7.4077, 0.8304, 0.6911, 0.0123};
const TissueCase axial{"peel_tissue_axial", 60.0, 10.4348, 0.0, 0.6964, 0.1432};

fe::FePeelProblem problem(const TissueCase& c, int level) {
  fe::FePeelProblem pb;
  pb.material = GohParameters::two_fibre_sheet(7.64, 996.6, 524.6, c.alpha_deg * pi / 180.0);
  pb.bonds.k_mean = c.k;
  pb.bonds.k_sd = c.k_sd;
  pb.bonds.l_crit_mean = c.l;
  pb.bonds.l_crit_sd = c.l_sd;
  pb.bonds.bond_area = 0.0347;
  pb.thickness = 0.5;
  pb.bonded_length = 4.0;
  pb.precrack_length = 0.25;
  pb.cell_length = 0.25;
  pb.cells_through_layer = 1;
  pb.refinement = level;
  pb.step = 0.02;
  pb.grip_travel = 8.0;
  pb.stop_fraction = 0.85;
  return pb;
}

void write_csv(const mesowall::Table& t, const std::string& path) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream o(path);
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    o << (i ? "," : "") << t.columns[i];
  o << "\n";
  for (const auto& r : t.rows) {
    for (std::size_t i = 0; i < r.size(); ++i)
      o << (i ? "," : "") << r[i];
    o << "\n";
  }
}

void convergence(const TissueCase& c) {
  const int n_levels = 3;
  std::vector<fe::FePeelRun> runs;
  for (int level = 0; level < n_levels; ++level) {
    const fe::FePeelProblem pb = problem(c, level);
    runs.push_back(fe::solve_peel(pb, MPI_COMM_WORLD));
    const fe::FePeelRun& r = runs.back();
    write_csv(r.table, "results/fe_peel/" + std::string(c.name) + "_r" + std::to_string(level) +
                           ".csv");
    std::printf("%s level %d: %ld dofs, %d steps, %d Newton, %d cuts, %.1f s wall; steady %.4f "
                "+- %.4f mN/mm, peak %.4f, arm stretch %.5f, G_app %.4f (G %.4f)\n",
                c.name, level, r.n_dofs, r.n_steps, r.newton_iterations, r.n_step_cuts,
                r.wall_seconds, r.steady_force, r.steady_force_sd, r.peak_force,
                r.steady_arm_stretch, r.apparent_toughness, r.toughness);
  }
  const fe::FePeelProblem pb = problem(c, 0);
  const GohMembraneLaw arm(GohMaterial(pb.material), pb.thickness / 2,
                           GohMembraneLaw::Frame::sheet);
  const PeelBalance b = t_peel_steady_state(arm, runs[0].toughness);
  const double e01 = std::abs(runs[1].steady_force - runs[0].steady_force);
  const double e12 = std::abs(runs[2].steady_force - runs[1].steady_force);
  const double p01 = std::abs(runs[1].peak_force - runs[0].peak_force);
  const double p12 = std::abs(runs[2].peak_force - runs[1].peak_force);
  std::printf("%s: energy balance %.4f mN/mm (G/2 %.4f, arm stretch %.5f); steady differences "
              "%.3g, %.3g (order %.2f); peak differences %.3g, %.3g (order %.2f)\n",
              c.name, b.force_per_width, runs[0].toughness / 2, b.lambda, e01, e12,
              std::log(e01 / e12) / std::log(2.0), p01, p12, std::log(p01 / p12) / std::log(2.0));
  EXPECT_NEAR(runs.back().steady_force, b.force_per_width, 0.02 * b.force_per_width);
  EXPECT_LT(e12, 0.02 * b.force_per_width);
}
} // namespace

TEST(FePeelTissue, CircumferentialStripConvergesToTheEnergyBalance) {
  convergence(circ);
}
TEST(FePeelTissue, AxialStripConvergesToTheEnergyBalance) {
  convergence(axial);
}

TEST(FePeelTissue, ViscousRegularisationMovesTheSteadyForceLittle) {
  fe::FePeelProblem pb = problem(circ, 1);
  const fe::FePeelRun plain = fe::solve_peel(pb, MPI_COMM_WORLD);
  pb.viscosity = 0.01 * 140.1; // 1 % of the peak traction per unit opening rate (per grip mm)
  const fe::FePeelRun visc = fe::solve_peel(pb, MPI_COMM_WORLD);
  std::printf("viscosity %.3g kPa: steady %.4f vs %.4f (%+.3f %%), peak %.4f vs %.4f, cuts %d vs "
              "%d, viscous dissipation %.4g of %.4g mJ/mm\n",
              pb.viscosity, visc.steady_force, plain.steady_force,
              100 * (visc.steady_force / plain.steady_force - 1), visc.peak_force,
              plain.peak_force, visc.n_step_cuts, plain.n_step_cuts, visc.table.rows.back()[6],
              visc.table.rows.back()[4]);
  EXPECT_NEAR(visc.steady_force, plain.steady_force, 0.01 * plain.steady_force);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
