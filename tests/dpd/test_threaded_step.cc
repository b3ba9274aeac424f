/// @file test_threaded_step.cc
/// @brief The threaded scene passes (scene.h "Threads"): forces, energies and Hessian triplets of
/// >= 10^4-particle sheets and tubes (both matrices, fibres, binding, edge / pressure loads) are
/// bitwise the same on 1, 2 and 3 threads and equal to the un-partitioned serial sums to
/// round-off; a short velocity-Verlet run is bitwise the same on 1, 2 and 3 threads.
#include "scene_test_support.h"

#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/velocity_verlet.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/threads.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/SparseCore>

#include <cmath>
#include <cstring>
#include <string>

namespace mesowall::dpd {
namespace {

using Model = MatrixConfig::Model;

/// A paper mesh (table-2 sheet or table-1 tube) enlarged to >= 10^4 particles, the table-1/2
/// two-fibre material, every term of its case on (edge forces or luminal pressure).
SceneConfig large_config(bool tube, Model model) {
  for (const auto& pm : mesh::paper_meshes()) {
    if (pm.name != (tube ? "table1_alpha30" : "table2_alpha30"))
      continue;
    SceneConfig c = test::two_fibre_scene(pm.name, pm.geometry, pm.fibres.l0, model);
    c.fibres = pm.fibres;
    c.fibres.diagonal = {test::table1_k1, test::table1_k2};
    LoadStep s;
    if (tube) {
      c.geometry.refinement = 2;
      c.geometry.length *= 1.5;
      s.pressure_kPa = 20.0;
    } else {
      c.geometry.width *= 1.45;
      c.geometry.length *= 1.45;
      s.edge_force_mN = 50.0;
    }
    c.load_path = {s};
    return c;
  }
  return {};
}

/// The scene of large_config in a stretched, perturbed state with its loads on.
Scene loaded_scene(bool tube, Model model) {
  Scene s = build_scene(large_config(tube, model));
  Positions& x = s.particles.x;
  if (tube) {
    x.topRows(2) *= 1.10;
    x.row(2) *= 1.05;
  } else {
    x.row(0) *= 1.05;
    x.row(1) *= 1.10;
  }
  const double a = 0.01 * s.config.geometry.l0 / (tube ? 4.0 : 1.0);
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int c = 0; c < 3; ++c)
      x(c, i) += a * std::sin(1.7 * static_cast<double>(i) + 2.3 * c);
  if (auto* p = dynamic_cast<LuminalPressure*>(s.find_term("luminal_pressure")))
    p->set_pressure(20.0);
  if (auto* e = dynamic_cast<EdgeForces*>(s.find_term("edge_forces")))
    for (std::size_t g = 0; g < 4; ++g)
      e->set_total_force(g,
                         Eigen::Vector3d::Unit(static_cast<int>(g / 2)) * (g % 2 ? 50.0 : -50.0));
  s.update_state();
  return s;
}

struct Evaluation {
  Positions f, f2;
  double e = 0.0, e2 = 0.0;
  Triplets h, h_full;
};

/// Every threaded pass of the scene on n threads.
Evaluation evaluate(Scene& s, int n) {
  Evaluation r;
  set_threads(n);
  tbb::task_arena arena(n);
  arena.execute([&] {
    r.e = s.compute_forces();
    r.f = s.particles.f;
    s.forces(s.particles.x, r.f2);
    r.e2 = s.energy(s.particles.x);
    s.hessian(s.particles.x, false, r.h);
    s.hessian(s.particles.x, true, r.h_full);
  });
  return r;
}

bool same_bits(const Positions& a, const Positions& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_triplets(const Triplets& a, const Triplets& b) {
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].row() != b[i].row() || a[i].col() != b[i].col() ||
        std::memcmp(&a[i].value(), &b[i].value(), sizeof(double)) != 0)
      return false;
  return true;
}

Eigen::SparseMatrix<double> matrix(const Triplets& t, Eigen::Index n) {
  Eigen::SparseMatrix<double> m(3 * n, 3 * n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

void check_scene(bool tube, Model model) {
  Scene s = loaded_scene(tube, model);
  const Eigen::Index n = s.particles.size();
  ASSERT_GE(n, 10000);
  ASSERT_GE(s.partition().n_blocks, 4);
  const Evaluation one = evaluate(s, 1);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Evaluation r = evaluate(s, threads);
    EXPECT_TRUE(same_bits(r.f, one.f));
    EXPECT_TRUE(same_bits(r.f2, one.f));
    EXPECT_EQ(std::memcmp(&r.e, &one.e, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&r.e2, &one.e, sizeof(double)), 0);
    EXPECT_TRUE(same_triplets(r.h, one.h));
    EXPECT_TRUE(same_triplets(r.h_full, one.h_full));
  }
  set_threads(0);
  // the un-partitioned serial sums: equal to round-off
  s.set_block_size(1 << 30);
  ASSERT_EQ(s.partition().n_blocks, 1);
  const Evaluation serial = evaluate(s, 1);
  const double fscale = serial.f.cwiseAbs().maxCoeff();
  EXPECT_LE((one.f - serial.f).cwiseAbs().maxCoeff(), 1e-12 * fscale);
  EXPECT_NEAR(one.e, serial.e, 1e-12 * std::abs(serial.e));
  const Eigen::SparseMatrix<double> k1 = matrix(one.h, n), k0 = matrix(serial.h, n);
  EXPECT_LE((k1 - k0).norm(), 1e-12 * k0.norm());
  const Eigen::SparseMatrix<double> j1 = matrix(one.h_full, n), j0 = matrix(serial.h_full, n);
  EXPECT_LE((j1 - j0).norm(), 1e-12 * j0.norm());
}

TEST(ThreadedStep, SheetWlcPowBitwiseAcrossThreads) {
  check_scene(false, Model::wlc_pow);
}
TEST(ThreadedStep, SheetNeoHookeanBitwiseAcrossThreads) {
  check_scene(false, Model::neo_hookean);
}
TEST(ThreadedStep, TubeWlcPowBitwiseAcrossThreads) {
  check_scene(true, Model::wlc_pow);
}
TEST(ThreadedStep, TubeNeoHookeanBitwiseAcrossThreads) {
  check_scene(true, Model::neo_hookean);
}

/// Positions after a short velocity-Verlet run (coefficients refreshed every step) on n threads.
Positions verlet_run(bool tube, int n) {
  Scene s = loaded_scene(tube, Model::wlc_pow);
  VerletOptions o;
  o.update_state_every = 1;
  o.check_every = 5;
  o.drag = 0.0;
  VelocityVerlet vv(s, nullptr, {}, o);
  set_threads(n);
  tbb::task_arena arena(n);
  arena.execute([&] {
    vv.initialize();
    for (int k = 0; k < 20; ++k)
      vv.step();
  });
  return s.particles.x;
}

TEST(ThreadedStep, VerletRunBitwiseAcrossThreads) {
  for (bool tube : {false, true}) {
    SCOPED_TRACE(tube ? "tube" : "sheet");
    const Positions x1 = verlet_run(tube, 1);
    EXPECT_TRUE(x1.allFinite());
    EXPECT_TRUE(same_bits(verlet_run(tube, 2), x1));
    EXPECT_TRUE(same_bits(verlet_run(tube, 3), x1));
  }
  set_threads(0);
}

/// set_threads() is the process-wide limit; the results do not depend on it.
TEST(ThreadedStep, SetThreadsKeepsResults) {
  Scene s = loaded_scene(false, Model::neo_hookean);
  set_threads(1);
  EXPECT_EQ(threads(), 1);
  const double e1 = s.compute_forces();
  const Positions f1 = s.particles.f;
  set_threads(2);
  EXPECT_EQ(threads(), 2);
  const double e2 = s.compute_forces();
  EXPECT_TRUE(same_bits(s.particles.f, f1));
  EXPECT_EQ(std::memcmp(&e1, &e2, sizeof(double)), 0);
  set_threads(0);
  EXPECT_GE(threads(), 1);
}

/// run_with_threads (SolverConfig::n_threads, the case entry `dpd/threads`) bounds the passes
/// inside it and leaves results unchanged.
TEST(ThreadedStep, RunWithThreadsBoundsTheArenaAndKeepsResults) {
  Scene s = loaded_scene(false, Model::neo_hookean);
  int seen = 0;
  Positions f1, f2;
  run_with_threads(1, [&] {
    seen = tbb::this_task_arena::max_concurrency();
    s.compute_forces();
    f1 = s.particles.f;
  });
  EXPECT_EQ(seen, 1);
  run_with_threads(2, [&] {
    seen = tbb::this_task_arena::max_concurrency();
    s.compute_forces();
    f2 = s.particles.f;
  });
  EXPECT_EQ(seen, 2);
  EXPECT_TRUE(same_bits(f1, f2));
  bool ran = false;
  run_with_threads(0, [&] { ran = true; });
  EXPECT_TRUE(ran);
}

} // namespace
} // namespace mesowall::dpd
