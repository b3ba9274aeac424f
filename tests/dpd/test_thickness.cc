// Thickness from incompressibility (paper §2.1.1, eqs. 2.4-2.5): h_t A_t conserved per triangle,
// matrix particle = mean of its triangles, fibre particle = distance-weighted mean of eq. 2.5,
// homogeneous stretch h = H / (λ1 λ2).
#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/mesh/tube.h>
#include <mesowall/dpd/thickness.h>

#include "scene_test_support.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

using namespace mesowall::dpd;

namespace {

WallMesh sheet(double alpha, int refinement = 0) {
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::sheet;
  g.width = 2.0;
  g.length = 1.5;
  g.thickness = 0.5;
  g.l0 = 0.2;
  g.refinement = refinement;
  FibreConfig f;
  f.alpha_deg = alpha;
  f.layout = FibreConfig::Layout::four_fibre;
  return make_sheet(g, f);
}

WallMesh tube(double alpha) {
  GeometryConfig g = test::table1_tube_geometry();
  g.length = 15.43;
  return make_tube(g, test::fibres(alpha, 0.0));
}

Positions perturbed(const WallMesh& m, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Positions x = m.X0;
  for (Eigen::Index p = 0; p < x.cols(); ++p)
    for (int d = 0; d < 3; ++d)
      x(d, p) += u(rng);
  return x;
}

double area(const Positions& x, const Triangle& t) {
  return 0.5 * (x.col(t[1]) - x.col(t[0])).cross(x.col(t[2]) - x.col(t[0])).norm();
}

} // namespace

TEST(Thickness, TriangleThicknessTimesAreaIsConservedUnderRandomDeformation) {
  for (const WallMesh& m : {sheet(40), tube(50)}) {
    const ThicknessField field(m);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Positions x = perturbed(m, 0.15 * 0.2, seed);
      Eigen::VectorXd hp, ht, areas;
      field.compute(x, hp, ht);
      field.triangle_areas(x, areas);
      ASSERT_EQ(ht.size(), static_cast<Eigen::Index>(m.topology.triangles.size()));
      for (std::size_t t = 0; t < m.topology.triangles.size(); ++t) {
        const double a0 = area(m.X0, m.topology.triangles[t]);
        const double a = area(x, m.topology.triangles[t]);
        EXPECT_NEAR(areas[t], a, 1e-14 * a);
        EXPECT_NEAR(ht[t] * a, m.triangle_h0[t] * a0, 1e-12 * m.triangle_h0[t] * a0);
      }
    }
  }
}

TEST(Thickness, ParticleThicknessFollowsEquations24And25) {
  for (const WallMesh& m : {sheet(30), sheet(40), tube(40)}) {
    const ThicknessField field(m);
    const Positions x = perturbed(m, 0.03, 7);
    Eigen::VectorXd hp, ht;
    field.compute(x, hp, ht);
    // Reference: brute force from the triangle list.
    const auto n = m.X0.cols();
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), cnt = Eigen::VectorXd::Zero(n);
    for (std::size_t k = 0; k < m.topology.triangles.size(); ++k) {
      const auto& t = m.topology.triangles[k];
      const double h = m.triangle_h0[k] * area(m.X0, t) / area(x, t);
      for (int v : t) {
        sum[v] += h;
        cnt[v] += 1;
      }
    }
    for (Eigen::Index p = 0; p < n; ++p)
      if (m.kind[p] == ParticleKind::matrix) {
        ASSERT_GT(cnt[p], 0);
        EXPECT_NEAR(hp[p], sum[p] / cnt[p], 1e-13);
      }
    for (const auto& b : m.topology.bindings) {
      const auto& t = m.topology.triangles[b.triangle];
      double d[3], D = 0;
      for (int k = 0; k < 3; ++k) {
        d[k] = (x.col(b.particle) - x.col(t[k])).norm();
        D += d[k];
      }
      double h = 0;
      for (int k = 0; k < 3; ++k)
        h += (D - d[k]) / (2 * D) * (sum[t[k]] / cnt[t[k]]);
      EXPECT_NEAR(hp[b.particle], h, 1e-13);
    }
  }
}

TEST(Thickness, HomogeneousStretchGivesIncompressibleThickness) {
  const WallMesh m = sheet(40);
  const ThicknessField field(m);
  for (const auto& [l1, l2] : {std::pair{1.3, 0.8}, std::pair{2.0, 1.5}, std::pair{0.6, 0.7}}) {
    Positions x = m.X0;
    x.row(0) *= l1;
    x.row(1) *= l2;
    Eigen::VectorXd hp, ht;
    field.compute(x, hp, ht);
    const double h = 0.5 / (l1 * l2);
    EXPECT_NEAR(ht.minCoeff(), h, 1e-12);
    EXPECT_NEAR(ht.maxCoeff(), h, 1e-12);
    EXPECT_NEAR(hp.minCoeff(), h, 1e-12); // weights of eq. 2.5 sum to one
    EXPECT_NEAR(hp.maxCoeff(), h, 1e-12);
  }
  // Rigid motion: thickness unchanged.
  Positions x = m.X0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  x = (R * x).colwise() + Eigen::Vector3d(1, -2, 0.5);
  Eigen::VectorXd hp, ht;
  field.compute(x, hp, ht);
  EXPECT_NEAR((hp - m.h0).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(Thickness, RejectsMismatchedInput) {
  const WallMesh m = sheet(30);
  const ThicknessField field(m);
  Positions x(3, 5);
  Eigen::VectorXd hp, ht;
  EXPECT_THROW(field.compute(x, hp, ht), std::runtime_error);
  WallMesh bad = m;
  bad.triangle_h0.resize(3);
  EXPECT_THROW(ThicknessField{bad}, std::runtime_error);
}

TEST(Thickness, TimingOnTheTable2Sheet) {
  const WallMesh m = make_sheet(test::table2_sheet_geometry(), test::fibres(40, 0.204));
  const ThicknessField field(m);
  const Positions x = perturbed(m, 0.01, 3);
  Eigen::VectorXd hp, ht;
  field.compute(x, hp, ht);
  const int reps = 500;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int r = 0; r < reps; ++r)
    field.compute(x, hp, ht);
  const double cpu_us = 1e6 * double(std::clock() - c0) / CLOCKS_PER_SEC / reps;
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
      reps;
  std::printf("ThicknessField::compute on %ld particles, %zu triangles: %.1f us CPU (%.1f us "
              "wall) per call\n",
              static_cast<long>(m.X0.cols()), m.topology.triangles.size(), cpu_us, us);
  EXPECT_GT(hp.minCoeff(), 0.0);
}
