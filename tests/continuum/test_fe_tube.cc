/// @file test_fe_tube.cc
/// @brief FE tube against the exact incompressible thick-wall solution (conventions §4.2): observed
/// h-convergence order of the inner radius for a two-fibre and a four-fibre tube, and the hard
/// two-fibre case (α = 30°, k2 = 524.6, open ends, 0 ... 20 kPa).
///
/// Expected order (Q2, degree 2). The exact solution is axisymmetric and smooth (all fibre
/// families stay in tension through the wall at the test pressures, so the tension-only switch
/// does not cut through the wall). The mesh is isoparametric (MappingQ2 on the cylindrical
/// manifold, support points exactly on the circles), so the geometry error of the quadratic arcs
/// is O(h³), the same order as the L2 / pointwise error of Q2 displacements, O(h^{k+1}) = O(h³).
/// The measured r_in is the mean radius of the inner-surface nodes, a nodal value, so O(h³) is
/// the expected order (nodal superconvergence would give up to h⁴; the fit may exceed 3).
/// The thick wall is exactly incompressible while the FE has U(J̃) with bulk modulus K: its
/// relative error ~ stress / K (measured: 3e-6 in r_in at K = 1e6 μ) is removed by Richardson
/// extrapolation in 1/K from K = 1e7 μ and 2e7 μ.

#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/thick_wall.h"

#include "convergence_test_support.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace mesowall::continuum;

namespace {

using test::fitted_order;

struct TubeStudy {
  GohParameters material;
  double R = 4.745, H = 0.43;
  fe::AxialMode mode = fe::AxialMode::open;
  double lambda_z = 1.0;
  std::vector<double> loads; ///< kPa; the error is taken at the last one
  int degree = 2;
  double bulk_ratio = 1e7;
  int n_circumferential0 = 4; ///< cells of the quarter ring at level 0 (× 2^level); radial 2^level
};

/// Relative r_in errors against the thick wall at levels 0 ... n_levels − 1 (prints a table).
std::vector<double> run_levels(const TubeStudy& s, int n_levels, std::vector<double>& h) {
  const ThickWallTube tw(GohMaterial(s.material), s.R, s.H, 256);
  const double P = s.loads.back();
  const TubeState exact =
      s.mode == fe::AxialMode::open ? tw.solve_open(P) : tw.solve_stretch(s.lambda_z, P);
  std::vector<double> err;
  std::printf("  level  cells   dofs  newton    r_in (FE)          r_in (thick wall)   rel. "
              "error   lambda_z\n");
  for (int level = 0; level < n_levels; ++level) {
    // Richardson extrapolation in 1/K removes the compressibility error O(stress / K) of the
    // FE against the incompressible thick wall: r(∞) = 2 r(2K) − r(K) + O(1/K²).
    double r_K[2] = {0, 0}, lz = 0;
    int newton = 0;
    long cells = 0, dofs = 0;
    for (int k = 0; k < 2; ++k) {
      fe::FeTubeProblem pb;
      pb.material = s.material;
      pb.material.bulk_modulus = 0.0;
      pb.R = s.R;
      pb.H = s.H;
      pb.axial_mode = s.mode;
      pb.lambda_z = s.lambda_z;
      pb.loads = s.loads;
      pb.n_radial = 1 << level;
      pb.n_circumferential = s.n_circumferential0 << level;
      pb.options.degree = s.degree;
      pb.options.bulk_modulus_ratio = s.bulk_ratio * (k + 1);
      const fe::FeRun run = fe::solve_tube(pb, MPI_COMM_WORLD);
      r_K[k] = run.table.column("r_in_mm").back();
      lz = run.table.column("lambda_z").back();
      for (int it : run.newton_iterations)
        newton += it;
      cells = run.n_cells;
      dofs = run.n_dofs;
    }
    const double r_in = 2 * r_K[1] - r_K[0];
    err.push_back(std::abs(r_in - exact.r_in) / exact.r_in);
    h.push_back(s.H / (1 << level));
    std::printf("  %5d %6ld %6ld %6d  %.12f  %.12f  %.3e  %.8f (exact %.8f)  K-correction "
                "%.1e\n",
                level, cells, dofs, newton, r_in, exact.r_in, err.back(), lz, exact.lambda_z,
                (r_in - r_K[0]) / exact.r_in);
  }
  const double order = fitted_order(h, err);
  std::printf("  fitted order of the r_in error: %.2f\n", order);
  return err;
}

/// Levels 0 ... 2: the fitted order of the r_in error is the expected O(h³) (within 0.3) and the
/// finest level's relative error is below 1e-4.
void expect_third_order_convergence(const TubeStudy& s) {
  std::vector<double> h;
  const std::vector<double> e = run_levels(s, 3, h);
  const double expected = 3.0;
  EXPECT_GE(fitted_order(h, e), expected - 0.3);
  EXPECT_LT(e.back(), 1e-4);
}

} // namespace

/// Two-fibre tube of paper fig. 3 / table 1 (α = 30° from the axis) at λz = 1, P = 8 kPa. (With
/// open ends the tube shortens to λz ≈ 0.4 and the fibres are slack in the outer part of the
/// wall: the tension-only switch cuts through the elements and the observed order drops to
/// ≈ 1.1, measured and documented in docs/fe.md; at λz = 1, I4 − 1 = (λθ² − 1) sin²α > 0
/// everywhere.)
TEST(FeTube, TwoFibreStretchedTubeConvergesToThickWallUnderRefinement) {
  TubeStudy s;
  s.material = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 30.0 * M_PI / 180.0);
  s.mode = fe::AxialMode::stretch;
  s.lambda_z = 1.0;
  s.loads = {4.0, 8.0};
  s.n_circumferential0 = 2; // coarse in θ: errors well above the round-off floor (~1e-7)
  s.bulk_ratio = 1e6; // K = 1e6 μ, 2e6 μ (extrapolated): MUMPS found K = 2e7 μ singular at level 2
  expect_third_order_convergence(s);
}

/// Four-fibre murine carotid of paper fig. 5 / table 3 at λz = 1.73, P = 100 mmHg.
TEST(FeTube, FourFibreStretchedTubeConvergesToThickWallUnderRefinement) {
  TubeStudy s;
  s.material = GohParameters::four_fibre_tube_table3();
  s.R = 0.191;
  s.H = 0.065;
  s.mode = fe::AxialMode::stretch;
  s.lambda_z = 1.73;
  s.loads = {6.0, 100 * 0.133322};
  expect_third_order_convergence(s);
}

/// The hard case: two-fibre α = 30°, k2 = 524.6, open ends, 0 ... 20 kPa in the
/// case's 10 load steps, with the case's FE settings (Q2, 2 × 16 cells, K = 1e5 μ as in
/// cases/tube_a30_*.prm): every step converges, λθ reaches ≈ 1.9 and follows the thick wall.
/// The goal (conventions §7) of the FE vs the thick wall at the quick run's level: r_in, λθ, λz
/// within 0.5 % (at the former K = 1000 μ λz was 1.02 % off: compressibility, not the mesh;
/// measured at K = 1e5 μ: ≤ 0.02 %).
TEST(FeTube, HardCaseTwoFibreAlpha30OpenTubeTo20kPaConverges) {
  const GohParameters p = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 30.0 * M_PI / 180.0);
  fe::FeTubeProblem pb;
  pb.material = p;
  pb.material.bulk_modulus = 1e5 * p.mu;
  for (int k = 1; k <= 10; ++k)
    pb.loads.push_back(2.0 * k);
  pb.n_radial = 2;
  pb.n_circumferential = 16;
  const fe::FeRun run = fe::solve_tube(pb, MPI_COMM_WORLD);
  ASSERT_EQ(run.table.rows.size(), pb.loads.size());
  const mesowall::Table exact =
      ThickWallTube(GohMaterial(p), pb.R, pb.H, 256).sweep_pressure(pb.loads);
  const auto lt = run.table.column("lambda_theta"), lt_ex = exact.column("lambda_theta");
  const auto ri = run.table.column("r_in_mm"), ri_ex = exact.column("r_in_mm");
  const auto lz = run.table.column("lambda_z"), lz_ex = exact.column("lambda_z");
  for (std::size_t k = 0; k < pb.loads.size(); ++k) {
    std::printf("P = %4.1f kPa: lambda_theta FE %.6f thick wall %.6f, r_in rel. diff %.2e, "
                "lambda_z rel. diff %.2e, %d Newton, %.2f s\n",
                pb.loads[k], lt[k], lt_ex[k], (ri[k] - ri_ex[k]) / ri_ex[k],
                (lz[k] - lz_ex[k]) / lz_ex[k], run.newton_iterations[k], run.step_seconds[k]);
    EXPECT_NEAR(ri[k] / ri_ex[k], 1.0, 5e-3);
    EXPECT_NEAR(lt[k] / lt_ex[k], 1.0, 5e-3);
    EXPECT_NEAR(lz[k] / lz_ex[k], 1.0, 5e-3);
  }
  EXPECT_GT(lt.back(), 1.8);
  std::printf("%ld dofs, %d step cuts, %.2f s total\n", run.n_dofs, run.n_step_cuts,
              run.wall_seconds);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
