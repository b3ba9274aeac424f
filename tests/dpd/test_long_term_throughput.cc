/// Quick force-evaluation throughput of every term on the table-2 sheet (~5.7k particles),
/// printed, never asserted (the Google Benchmarks of bench/ are the reference timings). Also
/// checks that the real generated mesh is stress free for the internal terms.
#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>

using namespace mesowall::dpd;

TEST(TermThroughput, Table2SheetForceEvaluationsPerSecond) {
  const GeometryConfig g = test::table2_sheet_geometry();
  FibreConfig fc;
  fc.layout = FibreConfig::Layout::two_fibre;
  fc.alpha_deg = 30.0;
  fc.diagonal = {996.6, 524.6};
  const WallMesh m = make_sheet(g, fc);
  std::printf("%s\n", m.summary().c_str());
  const Eigen::Index n = m.X0.cols();
  std::vector<FibreLaw> laws(m.topology.fibre_families.size(), FibreLaw{996.6, 524.6});
  std::vector<std::unique_ptr<ForceTerm>> terms;
  terms.push_back(std::make_unique<NeoHookeanMatrix>(m, 7.64));
  terms.push_back(std::make_unique<WlcPowSprings>(m, 7.64, 5.0, 2.0));
  terms.push_back(std::make_unique<AreaConstraint>(m, 7.64));
  terms.push_back(std::make_unique<FibreSprings>(m, laws));
  terms.push_back(std::make_unique<FibreMatrixBinding>(m, 1e4 * 7.64 * 0.5));
  terms.push_back(std::make_unique<LuminalPressure>(m, 1.0));
  auto edges = std::make_unique<EdgeForces>(m, std::vector<std::string>{"x_min", "x_max"});
  edges->set_total_force(0, Eigen::Vector3d(-50, 0, 0));
  edges->set_total_force(1, Eigen::Vector3d(50, 0, 0));
  terms.push_back(std::move(edges));
  // a stretched, slightly perturbed state so that fibres are in tension
  Positions x = m.X0;
  x.row(0) *= 1.05;
  x.row(1) *= 1.1;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      x(c, i) += u(rng);
  Positions f = Positions::Zero(3, n);
  double total_s = 0.0;
  for (const auto& t : terms) {
    if (t->is_internal()) { // generated mesh: stress free in the reference state
      Positions f0 = Positions::Zero(3, n);
      t->add_forces(m.X0, f0);
      EXPECT_LT(f0.cwiseAbs().maxCoeff(), 1e-8) << t->name();
    }
    // best of 40 batches of 10 evaluations: the machine is shared, the minimum is the cost
    double best = 1e300;
    for (int batch = 0; batch < 40; ++batch) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 10; ++k)
        t->add_forces(x, f);
      best = std::min(
          best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 10);
    }
    const double el = best;
    const int reps = 1;
    const auto t1 = std::chrono::steady_clock::now();
    Triplets h;
    t->add_hessian(x, h);
    const double th = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::printf("%-22s add_forces %8.1f us  %.3g particle-evaluations/s   add_hessian %.2f ms "
                "(%zu triplets)\n",
                t->name().c_str(), 1e6 * el / reps, n * reps / el, 1e3 * th, h.size());
    if (t->name() != "neo_hookean_matrix") // a scene holds one matrix model
      total_s += el / reps;
  }
  std::printf("wlc_pow + area + fibres + binding + pressure + edges: %.1f us per evaluation, "
              "%.3g particle-steps/s (forces only)\n",
              1e6 * total_s, n / total_s);
  EXPECT_TRUE(f.allFinite());
}
