// Building blocks of the meshes: diamond side rule, flat fibre lattice, point location and
// barycentric coordinates (checked against brute force).
#include <mesowall/dpd/mesh/binding.h>
#include <mesowall/dpd/mesh/fibre_lattice.h>
#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/mesh/wall.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace mesowall::dpd;
using namespace mesowall::dpd::mesh;

namespace {
constexpr double pi = 3.14159265358979323846;
}

TEST(MeshLattice, TubeFibreSideIsTheClosestWholeDiamondSide) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> R(0.1, 10), A(5, 85), L(0.01, 3);
  for (int k = 0; k < 200; ++k) {
    const double r = R(rng), a = A(rng) * pi / 180, req = std::min(L(rng), 3 * r);
    int n = 0;
    const double side = tube_fibre_side(r, a, req, &n);
    // Brute force over N.
    double best = std::numeric_limits<double>::infinity();
    int best_n = 0;
    for (int m = 1; m < 10000; ++m) {
      const double s = 2 * pi * r / (2 * m * std::sin(a));
      if (std::abs(s - req) < best) {
        best = std::abs(s - req);
        best_n = m;
      }
    }
    EXPECT_EQ(n, best_n);
    EXPECT_NEAR(2 * pi * r / (2 * side * std::sin(a)), n, 1e-9 * n);
  }
}

TEST(MeshLattice, FlatDiamondsHaveExactSidesAnglesAndCellAreas) {
  FibreLatticeParams p;
  p.side = 0.3;
  p.alpha = 35 * pi / 180;
  p.n_rows = 9;
  p.half_width = 2.0;
  p.u_centre = 1.0;
  p.four_fibre = true;
  const FibreLattice lat = make_fibre_lattice(p);
  ASSERT_EQ(lat.families.size(), 4u);
  // Cell area per bond: each interior vertex owns one diamond of area l0^2 sin 2α; summing
  // d_f0 * bond length over a family counts one diamond per bond (eq. A10, conventions §3).
  const double cell = p.side * p.side * std::sin(2 * p.alpha);
  for (const auto& fam : lat.families) {
    ASSERT_EQ(fam.bonds.size(), fam.d_f0.size());
    for (std::size_t b = 0; b < fam.bonds.size(); ++b) {
      const double len = (lat.uv[fam.bonds[b][1]] - lat.uv[fam.bonds[b][0]]).norm();
      EXPECT_NEAR(fam.d_f0[b] * len, cell, 1e-14) << fam.name;
    }
  }
  for (const auto& q : lat.uv)
    EXPECT_LE(std::abs(q.x() - p.u_centre), p.half_width + 1e-12);
  EXPECT_THROW(make_fibre_lattice(FibreLatticeParams{0.3, 0.0, 3}), std::runtime_error);
}

TEST(MeshLattice, LocatorAgreesWithBruteForceAndClampsOutside) {
  // An irregular flat triangulation: the table-2-like sheet with perturbed vertices.
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::sheet;
  g.width = 2;
  g.length = 2;
  g.l0 = 0.2;
  g.thickness = 0.1;
  FibreConfig none;
  none.layout = FibreConfig::Layout::none;
  FlatWall w = make_sheet_flat(g, none);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-0.03, 0.03);
  for (std::size_t i = 0; i < w.matrix.uv.size(); ++i) {
    const auto& q = w.matrix.uv[i];
    const bool edge = q.x() == 0 || q.y() == 0 ||
                      std::abs(q.x() - sheet_lattice(g).width) < 1e-12 ||
                      std::abs(q.y() - sheet_lattice(g).length) < 1e-12;
    if (!edge)
      w.matrix.uv[i] += Eigen::Vector2d(d(rng), d(rng));
  }
  std::vector<std::array<Eigen::Vector2d, 3>> corners;
  for (int t = 0; t < static_cast<int>(w.matrix.triangles.size()); ++t)
    corners.push_back(w.matrix.corners(t));
  const TriangleLocator loc(corners, 0.2);
  std::uniform_real_distribution<double> U(-0.3, 2.3);
  int n_inside = 0, n_out = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d p(U(rng), U(rng));
    const Location l = loc.locate(p);
    // Brute force: the triangles whose barycentric coordinates are all >= 0.
    int containing = -1;
    for (int t = 0; t < loc.size(); ++t) {
      const Eigen::Vector3d b = barycentric(p, corners[t][0], corners[t][1], corners[t][2]);
      if (b.minCoeff() >= -1e-12)
        containing = t;
    }
    ASSERT_GE(l.triangle, 0);
    EXPECT_GE(l.bary.minCoeff(), 0.0);
    EXPECT_NEAR(l.bary.sum(), 1.0, 1e-14);
    const auto& c = corners[l.triangle];
    const Eigen::Vector2d q = l.bary[0] * c[0] + l.bary[1] * c[1] + l.bary[2] * c[2];
    if (containing >= 0) {
      ++n_inside;
      EXPECT_TRUE(l.inside);
      EXPECT_NEAR((q - p).norm(), 0.0, 1e-12);
    } else {
      ++n_out;
      EXPECT_FALSE(l.inside);
      // Clamped to the nearest point of the rectangle (edges are straight and unperturbed).
      const Eigen::Vector2d nearest(std::clamp(p.x(), 0.0, sheet_lattice(g).width),
                                    std::clamp(p.y(), 0.0, sheet_lattice(g).length));
      EXPECT_NEAR((q - nearest).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_GT(n_inside, 1000);
  EXPECT_GT(n_out, 100);
}

TEST(MeshLattice, PeriodicLocatorFindsPointsAcrossTheSeam) {
  // Two triangles covering [0, 1) x [0, 1] periodic in u with period 1, the seam triangle
  // unwrapped beyond u = 1.
  std::vector<std::array<Eigen::Vector2d, 3>> c = {
      {Eigen::Vector2d(0.5, 0), Eigen::Vector2d(1.5, 0), Eigen::Vector2d(1.0, 1)},
      {Eigen::Vector2d(0.0, 1), Eigen::Vector2d(0.5, 0), Eigen::Vector2d(1.0, 1)}};
  const TriangleLocator loc(c, 0.5, 1.0);
  const Location l = loc.locate(Eigen::Vector2d(0.05, 0.02)); // = (1.05, 0.02) in triangle 0
  EXPECT_TRUE(l.inside);
  EXPECT_EQ(l.triangle, 0);
  EXPECT_DOUBLE_EQ(l.shift, 1.0);
  const Eigen::Vector2d q = l.bary[0] * c[0][0] + l.bary[1] * c[0][1] + l.bary[2] * c[0][2];
  EXPECT_NEAR(q.x(), 1.05, 1e-14);
  EXPECT_NEAR(q.y(), 0.02, 1e-14);
}

TEST(MeshLattice, ResolvedGeometryIsTheGeneratedOne) {
  const GeometryConfig g = test::table2_sheet_geometry();
  FibreConfig f;
  const GeometryConfig r = resolved_geometry(g);
  EXPECT_NEAR(r.width, 49 * 0.206, 1e-12);
  EXPECT_NEAR(r.length, 56 * 0.206 * std::sqrt(3.0) / 2, 1e-12);
  const WallMesh m = make_wall(g, f);
  EXPECT_NEAR(m.X0.row(0).maxCoeff() - m.X0.row(0).minCoeff(), r.width, 1e-12);
  EXPECT_NEAR(m.X0.row(1).maxCoeff() - m.X0.row(1).minCoeff(), r.length, 1e-12);
  // Resolving twice changes nothing; the resolved geometry generates the same mesh.
  EXPECT_EQ(resolved_geometry(r).width, r.width);
  EXPECT_EQ(make_wall(r, f).X0.cols(), m.X0.cols());
  GeometryConfig t; // tube defaults: R = 4.745, l0 = 1.485, length 10
  t.length = 1.0;
  t.radius = 0.191;
  t.l0 = 0.04277;
  const GeometryConfig rt = resolved_geometry(t);
  const WallMesh mt = make_wall(t, f);
  EXPECT_NEAR(mt.X0.row(2).maxCoeff(), rt.length, 1e-12);
  EXPECT_EQ(mt.n_matrix_particles(), 28 * 28); // 1 mm: 27 ring spacings
}
