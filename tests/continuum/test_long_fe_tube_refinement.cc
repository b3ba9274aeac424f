/// @file test_long_fe_tube_refinement.cc
/// @brief Refinement table of the FE two-fibre tube (paper fig. 3, α = 30°, open ends,
/// 0 ... 20 kPa in 10 load steps, the `tube_a30_*` case): per refinement level the DoFs, Newton
/// iterations, wall time per load step and the inner-radius error against the exact thick wall
/// (conventions §4.2), for the case's bulk modulus K = 1000 μ and for K = 1e6 μ. Label `long`.
/// Asserts only physics (the errors decrease under refinement, K = 1000 μ stays below 0.5 %); the
/// timings are printed. Slow: level 2 (19737 DoFs) takes minutes.

#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/thick_wall.h"

#include "convergence_test_support.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace mesowall::continuum;

namespace {

using test::fitted_order;

/// Prints the table for levels 0 ... n_levels − 1 and returns the max relative r_in errors.
std::vector<double> table(double bulk_ratio, int n_levels, int degree, std::vector<double>& h) {
  const GohParameters p = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 30.0 * M_PI / 180.0);
  const double R = 4.745, H = 0.43;
  std::vector<double> loads;
  for (int k = 1; k <= 10; ++k)
    loads.push_back(2.0 * k);
  const ThickWallTube tw(GohMaterial(p), R, H, 256);
  const mesowall::Table exact = tw.sweep_pressure(loads);
  const auto r_exact = exact.column("r_in_mm");
  std::printf("\nQ%d, K = %.0e mu, 0-20 kPa in 10 steps (mesh 2^l x 16*2^l x 1 cells, quarter "
              "ring)\n",
              degree, bulk_ratio);
  std::printf("level  cells    dofs  newton  newton/step  s/step  total s  max rel. err r_in  "
              "err at 20 kPa  lambda_theta(20)\n");
  std::vector<double> errors;
  for (int level = 0; level < n_levels; ++level) {
    fe::FeTubeProblem pb;
    pb.material = p;
    pb.material.bulk_modulus = 0.0;
    pb.R = R;
    pb.H = H;
    pb.loads = loads;
    pb.n_radial = 2 << level;
    pb.n_circumferential = 16 << level;
    pb.options.degree = degree;
    pb.options.bulk_modulus_ratio = bulk_ratio;
    const fe::FeRun run = fe::solve_tube(pb, MPI_COMM_WORLD);
    const auto r = run.table.column("r_in_mm");
    double err = 0;
    for (std::size_t k = 0; k < r.size(); ++k)
      err = std::max(err, std::abs(r[k] - r_exact[k]) / r_exact[k]);
    int newton = 0;
    double seconds = 0;
    for (std::size_t k = 0; k < run.newton_iterations.size(); ++k)
      newton += run.newton_iterations[k], seconds += run.step_seconds[k];
    std::printf("%5d %6ld %7ld %7d %12.1f %7.2f %8.2f %18.3e %14.3e %17.6f\n", level, run.n_cells,
                run.n_dofs, newton, double(newton) / loads.size(), seconds / loads.size(),
                run.wall_seconds, err, std::abs(r.back() - r_exact.back()) / r_exact.back(),
                run.table.column("lambda_theta").back());
    errors.push_back(err);
    h.push_back(H / pb.n_radial);
  }
  if (errors.size() > 1)
    std::printf("fitted order of the max r_in error: %.2f\n", fitted_order(h, errors));
  return errors;
}

} // namespace

// The open two-fibre tube's fibres are slack in the outer part of the wall at low pressure: the
// tension-only recruitment front runs through the elements and the max-over-the-sweep error
// converges at order ≈ 1.2 only (measured: 8.8e-5, 2.7e-5, 1.7e-5 at levels 0-2, K = 1e6 μ),
// so only the decrease is asserted here; test_fe_tube.cc asserts the order on smooth states.
TEST(FeTubeRefinement, TwoFibreTubeTableBulk1e6) {
  std::vector<double> h;
  const std::vector<double> e = table(1e6, 3, 2, h);
  EXPECT_LT(e.back(), e.front());
}

TEST(FeTubeRefinement, TwoFibreTubeTableBulk1000) {
  std::vector<double> h;
  const std::vector<double> e = table(1000.0, 3, 2, h);
  // K = 1000 μ: the compressibility error (~ stress / K) is a floor the refinement cannot
  // remove; the error stays below 0.5 % (the speed goal's accuracy).
  EXPECT_LT(e.back(), 5e-3);
}

TEST(FeTubeRefinement, TwoFibreTubeTableQ1Bulk1e6) {
  std::vector<double> h;
  const std::vector<double> e = table(1e6, 3, 1, h);
  EXPECT_LT(e.back(), e.front());
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
