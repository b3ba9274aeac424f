// The AVX2 and the baseline (SSE2) builds of the blocked kernels (mesowall/dpd/simd.h) give the
// same thickness field, frozen coefficients and forces to the bit, on the table-1 tube (wlc_pow,
// POW exponents 2, 1 and 2.5, springs beyond the WLC guard) and a table-2 sheet (more than one
// block of springs, triangles and fibre particles). The physics of each kernel is asserted by its
// term's own tests (finite differences, closed forms), which run with the default build.
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/simd.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

using namespace mesowall::dpd;

namespace {

/// Restores the default level when a test ends.
struct LevelGuard {
  simd::Level saved = simd::level();
  ~LevelGuard() { simd::set_level(saved); }
};

struct State {
  Eigen::VectorXd hp, ht, area_h, ratio;
  Positions f;
};

/// Refresh and forces of every term of `c`'s scene in a stretched, perturbed state, with the
/// kernels of `level`.
State run(const SceneConfig& c, simd::Level level) {
  simd::set_level(level);
  Scene s = build_scene(c);
  Positions& x = s.particles.x;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const double l0 = c.geometry.l0;
  if (c.geometry.kind == GeometryConfig::Kind::tube)
    x.topRows(2) *= 1.3;
  else
    x.row(0) *= 1.2;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int a = 0; a < 3; ++a)
      x(a, i) += u(rng) * l0;
  x.col(0) += Eigen::Vector3d(6.0 * l0, 0.0, 0.0); // its matrix springs beyond the WLC guard
  if (auto* p = dynamic_cast<LuminalPressure*>(s.find_term("luminal_pressure")))
    p->set_pressure(20.0);
  s.update_state();
  State r;
  r.hp = s.particles.thickness;
  r.ht = s.triangle_thickness;
  const auto n_t = static_cast<Eigen::Index>(s.mesh.topology.triangles.size());
  r.area_h.setZero(n_t);
  r.ratio.setZero(n_t);
  if (const auto* a = dynamic_cast<const AreaConstraint*>(s.find_term("area_constraint")))
    for (Eigen::Index t = 0; t < n_t; ++t)
      r.area_h[t] = a->thickness(static_cast<std::size_t>(t));
  if (const auto* p = dynamic_cast<const LuminalPressure*>(s.find_term("luminal_pressure")))
    for (Eigen::Index t = 0; t < n_t; ++t)
      r.ratio[t] = p->ratio(static_cast<std::size_t>(t));
  r.f = Positions::Zero(3, x.cols());
  for (const auto& t : s.terms)
    t->add_forces(x, r.f);
  EXPECT_TRUE(r.f.allFinite()) << c.name;
  return r;
}

void expect_bitwise_equal(const SceneConfig& c) {
  const State a = run(c, simd::Level::baseline);
  const State b = run(c, simd::Level::avx2);
  ASSERT_EQ(a.hp.size(), b.hp.size());
  for (Eigen::Index i = 0; i < a.hp.size(); ++i)
    EXPECT_EQ(a.hp[i], b.hp[i]) << c.name << ": thickness of particle " << i;
  for (Eigen::Index t = 0; t < a.ht.size(); ++t) {
    EXPECT_EQ(a.ht[t], b.ht[t]) << c.name << ": h_t of triangle " << t;
    EXPECT_EQ(a.area_h[t], b.area_h[t]) << c.name << ": area-constraint h_t of triangle " << t;
    EXPECT_EQ(a.ratio[t], b.ratio[t]) << c.name << ": pressure ratio of triangle " << t;
  }
  for (Eigen::Index i = 0; i < a.f.cols(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(a.f(k, i), b.f(k, i)) << c.name << ": force " << k << " of particle " << i;
}

SceneConfig pressurized_tube(MatrixConfig::Model model, double pow_exponent) {
  SceneConfig c = test::table1_tube("tube_m" + std::to_string(pow_exponent), model);
  c.matrix.pow_exponent = pow_exponent;
  LoadStep s;
  s.pressure_kPa = 20.0;
  c.load_path = {s};
  return c;
}

} // namespace

TEST(SimdKernels, Avx2AndBaselineGiveBitwiseTheSameRefreshAndForces) {
  if (!simd::avx2_available())
    GTEST_SKIP() << "no AVX2 kernels on this CPU/build: only the baseline runs";
  LevelGuard guard;
  for (double m : {2.0, 1.0, 2.5})
    expect_bitwise_equal(pressurized_tube(MatrixConfig::Model::wlc_pow, m));
  expect_bitwise_equal(pressurized_tube(MatrixConfig::Model::neo_hookean, 2.0));
  SceneConfig sheet = test::table2_sheet("sheet", MatrixConfig::Model::wlc_pow, 3.0);
  LoadStep s;
  s.edge_force_mN = 10.0;
  sheet.load_path = {s};
  expect_bitwise_equal(sheet);
}

TEST(SimdKernels, LevelCanBeChosenAndUnavailableAvx2IsRefused) {
  LevelGuard guard;
  simd::set_level(simd::Level::baseline);
  EXPECT_EQ(simd::level(), simd::Level::baseline);
  EXPECT_FALSE(simd::use_avx2());
  if (simd::avx2_available()) {
    simd::set_level(simd::Level::avx2);
    EXPECT_EQ(simd::level(), simd::Level::avx2);
  } else {
    EXPECT_THROW(simd::set_level(simd::Level::avx2), std::runtime_error);
  }
}
