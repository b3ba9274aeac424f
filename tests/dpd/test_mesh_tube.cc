// Tube meshes (conventions §3 "Meshes", paper tables 1 and 3): counts, whole diamonds, α = 30°
// coincidence, bindings, orientation, groups, refinement, topology.
#include <mesowall/dpd/mesh/tube.h>

#include "scene_test_support.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

using namespace mesowall::dpd;
using namespace mesowall::dpd::mesh;

namespace {

constexpr double pi = 3.14159265358979323846;

/// The table-1 tube geometry with a requested length (15.43 mm) that the generator rounds to 12
/// ring spacings.
GeometryConfig table1_tube() {
  GeometryConfig g = test::table1_tube_geometry();
  g.length = 15.43;
  return g;
}

using test::fibres;

GeometryConfig table3_tube() {
  GeometryConfig g;
  g.radius = 0.5 * (0.447 - 0.065);
  g.thickness = 0.065;
  g.l0 = 0.04277;
  g.length = 1.1135;
  return g;
}

// Matrix particle (ring j, index i) in flat coordinates, from the documented layout.
Eigen::Vector2d matrix_uv(const TubeLattice& t, double R, int p) {
  const int j = p / t.n_theta, i = p % t.n_theta;
  return {R * 2.0 * pi * (i + 0.5 * (j % 2)) / t.n_theta, j * t.s};
}

} // namespace

TEST(MeshTube, Table1CountsMatchThePaper) {
  const GeometryConfig g = table1_tube();
  struct Row {
    double alpha, l0;
    int paper;
  };
  for (const Row r : {Row{50, 1.485, 221}, Row{40, 1.440, 240}, Row{30, 1.484, 260}}) {
    const WallMesh m = make_tube(g, fibres(r.alpha, r.l0));
    const TubeFibres tf = tube_fibres(g, fibres(r.alpha, r.l0));
    std::printf("table 1, alpha %2.0f: matrix %d (paper 260), fibre %d (paper %d), diamond side "
                "%.5f (paper %.3f), %d diamonds around, %d rows; %s\n",
                r.alpha, m.n_matrix_particles(), m.n_fibre_particles(), r.paper, tf.side, r.l0,
                tf.n_around, tf.n_rows, m.summary().c_str());
    EXPECT_EQ(m.n_matrix_particles(), 260);
    EXPECT_EQ(m.n_fibre_particles(), r.paper);
    // Whole diamonds around: 2πR / (2 l0 sin α) is an integer.
    const double n = 2 * pi * g.radius / (2 * tf.side * std::sin(r.alpha * pi / 180));
    EXPECT_NEAR(n, std::round(n), 1e-12 * n);
  }
  const TubeLattice t = tube_lattice(g);
  EXPECT_EQ(t.n_theta, 20);
  EXPECT_EQ(t.n_rings, 13);
  EXPECT_NEAR(t.length, 12 * (2 * pi * 4.745 / 20) * std::sqrt(3.0) / 2, 1e-12);
}

TEST(MeshTube, Table3FourFibreCounts) {
  const GeometryConfig g = table3_tube();
  const FibreConfig f = fibres(30, 0.04311, FibreConfig::Layout::four_fibre);
  const WallMesh m = make_tube(g, f);
  const TubeFibres tf = tube_fibres(g, f);
  std::printf("table 3: matrix %d (paper 868), fibre %d (paper 812), side %.5f mm (paper "
              "0.04311), length %.5f; %s\n",
              m.n_matrix_particles(), m.n_fibre_particles(), tf.side, tube_lattice(g).length,
              m.summary().c_str());
  EXPECT_EQ(m.n_matrix_particles(), 868);
  // Our fibre rows span the whole tube (31 rows); the paper's 812 = 28 x 29 rows.
  EXPECT_EQ(m.n_fibre_particles(), 868);
  ASSERT_EQ(m.topology.fibre_families.size(), 4u);
  // Circumferential diagonals 2 l0 sin α, axial 2 l0 cos α (flat lattice).
  const FlatWall w = make_tube_flat(g, f);
  const double l = w.fibres.side, a = 30 * pi / 180;
  for (const auto& fam : w.fibres.families) {
    const double expect = fam.name == "circumferential" ? 2 * l * std::sin(a)
                          : fam.name == "axial"         ? 2 * l * std::cos(a)
                                                        : l;
    const double d_f0 = fam.name == "circumferential" ? l * std::cos(a)
                        : fam.name == "axial"         ? l * std::sin(a)
                                                      : l * std::sin(2 * a);
    ASSERT_FALSE(fam.bonds.empty()) << fam.name;
    for (std::size_t b = 0; b < fam.bonds.size(); ++b) {
      Eigen::Vector2d d = w.fibres.uv[fam.bonds[b][1]] - w.fibres.uv[fam.bonds[b][0]];
      d.x() -= w.fibres.period * std::round(d.x() / w.fibres.period);
      EXPECT_NEAR(d.norm(), expect, 1e-12 * expect) << fam.name;
      EXPECT_NEAR(fam.d_f0[b], d_f0, 1e-15) << fam.name;
    }
  }
  // Every vertex has one bond of each family leaving it, except the top rows (no wrap in z).
  const int per_ring = tf.n_around;
  EXPECT_EQ(w.fibres.families[2].bonds.size(), static_cast<std::size_t>(per_ring * tf.n_rows));
  EXPECT_EQ(w.fibres.families[3].bonds.size(),
            static_cast<std::size_t>(per_ring * (tf.n_rows - 2)));
}

TEST(MeshTube, WholeDiamondsAroundTheTube) {
  const GeometryConfig g = table1_tube();
  for (double alpha : {50.0, 40.0, 30.0, 17.0, 65.0}) {
    const FlatWall w = make_tube_flat(g, fibres(alpha, 0.0));
    const double l = w.fibres.side;
    const double a = alpha * pi / 180;
    const double C = 2 * pi * g.radius;
    EXPECT_NEAR(w.fibres.period, C, 1e-12 * C);
    for (int fam = 0; fam < 2; ++fam) {
      const auto& F = w.fibres.families[fam];
      // Every vertex below the last row starts one bond of each family: diamonds close around.
      int n_below_last = 0;
      for (int r : w.fibres.row)
        n_below_last += r + 1 < w.fibres.row.back() + 1 ? 1 : 0;
      EXPECT_EQ(static_cast<int>(F.bonds.size()), n_below_last) << alpha;
      for (const auto& b : F.bonds) {
        Eigen::Vector2d d = w.fibres.uv[b[1]] - w.fibres.uv[b[0]];
        d.x() -= C * std::round(d.x() / C);
        EXPECT_NEAR(d.norm(), l, 1e-12 * l) << alpha;
        // Direction ±α from the axis.
        EXPECT_NEAR(std::atan2(std::abs(d.x()), d.y()), a, 1e-12) << alpha;
        EXPECT_GT(d.x() * (fam == 0 ? 1 : -1), 0.0);
      }
      for (double d0 : F.d_f0)
        EXPECT_NEAR(d0, l * std::sin(2 * a), 1e-15);
    }
  }
}

TEST(MeshTube, Alpha30FibreParticlesCoincideWithMatrixVertices) {
  const GeometryConfig g = table1_tube();
  const WallMesh m = make_tube(g, fibres(30, 1.484));
  const int n_m = m.n_matrix_particles();
  ASSERT_EQ(m.n_fibre_particles(), n_m);
  std::set<int> hit;
  for (const auto& b : m.topology.bindings) {
    int vertex = -1;
    for (int k = 0; k < 3; ++k)
      if (b.bary[k] == 1.0)
        vertex = m.topology.triangles[b.triangle][k];
    ASSERT_GE(vertex, 0) << "fibre " << b.particle << " not on a vertex";
    EXPECT_EQ((m.X0.col(b.particle) - m.X0.col(vertex)).norm(), 0.0);
    hit.insert(vertex);
  }
  EXPECT_EQ(static_cast<int>(hit.size()), n_m); // one fibre particle on every matrix vertex
  // The diamond sides are matrix edges.
  std::set<std::pair<int, int>> edges;
  for (const auto& e : m.topology.matrix_edges)
    edges.insert({e[0], e[1]});
  std::map<int, int> vertex_of;
  for (const auto& b : m.topology.bindings)
    for (int k = 0; k < 3; ++k)
      if (b.bary[k] == 1.0)
        vertex_of[b.particle] = m.topology.triangles[b.triangle][k];
  for (const auto& fam : m.topology.fibre_families)
    for (const auto& bond : fam.bonds) {
      int a = vertex_of[bond[0]], c = vertex_of[bond[1]];
      EXPECT_TRUE(edges.count({std::min(a, c), std::max(a, c)})) << fam.name;
    }
}

TEST(MeshTube, BindingsAreBarycentricPointsOfTheFlatTriangles) {
  const GeometryConfig g = table1_tube();
  for (double alpha : {50.0, 40.0, 30.0}) {
    const FlatWall w = make_tube_flat(g, fibres(alpha, 0.0));
    const WallMesh& m = w.mesh;
    const TubeLattice t = tube_lattice(g);
    const double C = 2 * pi * g.radius;
    ASSERT_EQ(m.topology.bindings.size(), static_cast<std::size_t>(m.n_fibre_particles()));
    EXPECT_EQ(w.n_clamped, 0);
    for (std::size_t k = 0; k < m.topology.bindings.size(); ++k) {
      const Binding& b = m.topology.bindings[k];
      EXPECT_EQ(m.kind[b.particle], ParticleKind::fibre);
      EXPECT_GE(b.bary.minCoeff(), 0.0);
      EXPECT_LE(b.bary.maxCoeff(), 1.0);
      EXPECT_NEAR(b.bary.sum(), 1.0, 1e-14);
      const auto& tri = m.topology.triangles[b.triangle];
      // 3D: the fibre particle sits at the barycentric point of the flat triangle.
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c)
        x += b.bary[c] * m.X0.col(tri[c]);
      EXPECT_NEAR((x - m.X0.col(b.particle)).norm(), 0.0, 1e-13);
      // Flat: the barycentric point of the unrolled triangle (layout recomputed here) is the
      // lattice vertex (end rows moved onto the end planes).
      Eigen::Vector2d q = Eigen::Vector2d::Zero();
      const Eigen::Vector2d c0 = matrix_uv(t, g.radius, tri[0]);
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector2d uv = matrix_uv(t, g.radius, tri[c]);
        uv.x() -= C * std::round((uv.x() - c0.x()) / C);
        q += b.bary[c] * uv;
      }
      Eigen::Vector2d target = w.fibres.uv[w.fibre_vertex[k]];
      const int row = w.fibres.row[w.fibre_vertex[k]];
      if (row == 0)
        target.y() = 0;
      if (row == tube_fibres(g, fibres(alpha, 0.0)).n_rows - 1)
        target.y() = t.length;
      Eigen::Vector2d d = q - target;
      d.x() -= C * std::round(d.x() / C);
      EXPECT_NEAR(d.norm(), 0.0, 1e-12) << alpha << " fibre " << k;
    }
  }
}

TEST(MeshTube, TrianglesAreCounterClockwiseSeenFromOutside) {
  const GeometryConfig g = table1_tube();
  const WallMesh m = make_tube(g, fibres(40, 0.0));
  for (const auto& t : m.topology.triangles) {
    const Eigen::Vector3d a = m.X0.col(t[0]), b = m.X0.col(t[1]), c = m.X0.col(t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    Eigen::Vector3d centre = (a + b + c) / 3;
    centre.z() = 0;
    EXPECT_GT(n.dot(centre.normalized()), 0.99 * n.norm()); // outward, nearly radial
  }
}

TEST(MeshTube, EndGroupsHoldTheEndRingsAndFibreEndRows) {
  const GeometryConfig g = table1_tube();
  for (double alpha : {50.0, 40.0, 30.0}) {
    const FibreConfig f = fibres(alpha, 0.0);
    const WallMesh m = make_tube(g, f);
    const TubeLattice t = tube_lattice(g);
    const TubeFibres tf = tube_fibres(g, f);
    const auto& zmin = m.topology.groups.at("z_min");
    const auto& zmax = m.topology.groups.at("z_max");
    EXPECT_EQ(static_cast<int>(zmin.size()), t.n_theta + tf.n_around);
    EXPECT_EQ(static_cast<int>(zmax.size()), t.n_theta + tf.n_around);
    for (int p : zmin)
      EXPECT_EQ(m.X0(2, p), 0.0);
    for (int p : zmax)
      EXPECT_EQ(m.X0(2, p), t.length);
    double zlo = 1e300, zhi = -1e300;
    for (int p = 0; p < m.X0.cols(); ++p) {
      zlo = std::min(zlo, m.X0(2, p));
      zhi = std::max(zhi, m.X0(2, p));
    }
    EXPECT_EQ(zlo, 0.0);
    EXPECT_EQ(zhi, t.length);
    // Matrix particles on the mid-surface radius.
    for (int p = 0; p < m.n_matrix_particles(); ++p)
      EXPECT_NEAR(m.X0.col(p).head<2>().norm(), g.radius, 1e-12);
  }
}

TEST(MeshTube, TopologyIsAnOpenCylinder) {
  const GeometryConfig g = table1_tube();
  const WallMesh m = make_tube(g, fibres(50, 0.0));
  const test::SurfaceCounts s = test::surface_counts(m);
  EXPECT_LE(s.max_edge_use, 2);
  EXPECT_EQ(s.n_edges, static_cast<int>(m.topology.matrix_edges.size()));
  const int V = m.n_matrix_particles(), E = s.n_edges;
  const int F = static_cast<int>(m.topology.triangles.size());
  EXPECT_EQ(V - E + F, 0);               // annulus
  EXPECT_EQ(s.n_boundary_edges, 2 * 20); // two end rings of 20 edges
  // Reference thickness everywhere.
  EXPECT_EQ(m.h0.size(), m.X0.cols());
  EXPECT_EQ(m.triangle_h0.size(), F);
  EXPECT_DOUBLE_EQ(m.h0.minCoeff(), 0.43);
  EXPECT_DOUBLE_EQ(m.triangle_h0.maxCoeff(), 0.43);
}

TEST(MeshTube, RefinementQuadruplesTheParticles) {
  GeometryConfig g = table1_tube();
  const FibreConfig f = fibres(40, 1.440);
  int prev_m = 0, prev_f = 0;
  double prev_side = 0;
  for (int r = 0; r <= 3; ++r) {
    g.refinement = r;
    const auto t0 = std::chrono::steady_clock::now();
    const WallMesh m = make_tube(g, f);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const TubeFibres tf = tube_fibres(g, f);
    std::printf("refinement %d: %s, %.2f ms\n", r, m.summary().c_str(), ms);
    EXPECT_NEAR(tube_lattice(g).length, tube_lattice(table1_tube()).length, 1e-12);
    if (r > 0) {
      const double qm = double(m.n_matrix_particles()) / prev_m;
      const double qf = double(m.n_fibre_particles()) / prev_f;
      EXPECT_GT(qm, 3.6);
      EXPECT_LT(qm, 4.0);
      EXPECT_GT(qf, 3.6);
      EXPECT_LT(qf, 4.0);
      EXPECT_NEAR(tf.side, prev_side / 2, 1e-12);
    }
    prev_m = m.n_matrix_particles();
    prev_f = m.n_fibre_particles();
    prev_side = tf.side;
  }
}

TEST(MeshTube, RejectsInvalidInput) {
  GeometryConfig g = table1_tube();
  g.radius = -1;
  EXPECT_THROW(make_tube(g, fibres(30, 0)), std::runtime_error);
  g = table1_tube();
  EXPECT_THROW(make_tube(g, fibres(90, 0)), std::runtime_error);
  FibreConfig none;
  none.layout = FibreConfig::Layout::none;
  const WallMesh m = make_tube(g, none);
  EXPECT_EQ(m.n_fibre_particles(), 0);
  EXPECT_TRUE(m.topology.fibre_families.empty());
}

// EndRows::lattice: every fibre row at its lattice position (no end-row bond turned), as many
// whole row spacings of the level as fit inside the tube, centred; the same lattice as the
// default except at the ends, and the end groups hold matrix particles only.
/// Calls check(level, alpha, g, f) for the table-1 tube at refinement levels 0 and 1 and
/// alpha = 50, 40 deg (the table's diamond sides) with the given end rows.
template <class Check>
void for_each_table1_tube(FibreConfig::EndRows rows, Check check) {
  for (int level : {0, 1}) {
    GeometryConfig g = table1_tube();
    g.refinement = level;
    for (double alpha : {50.0, 40.0}) {
      FibreConfig f = fibres(alpha, alpha == 40.0 ? 1.440 : 1.485);
      f.end_rows = rows;
      check(level, alpha, g, f);
    }
  }
}

TEST(MeshTube, LatticeEndRowsKeepEveryBondExactInsideTheTube) {
  for_each_table1_tube(FibreConfig::EndRows::lattice, [](int level, double alpha,
                                                         const GeometryConfig& g,
                                                         const FibreConfig& f) {
      const FlatWall w = make_tube_flat(g, f);
      const TubeLattice t = tube_lattice(g);
      const TubeFibres tf = tube_fibres(g, f);
      const double a = alpha * pi / 180.0, spacing = tf.side * std::cos(a);
      // whole spacings inside, and one more would not fit
      EXPECT_LE((tf.n_rows - 1) * spacing, t.length * (1 + 1e-12));
      EXPECT_GT(tf.n_rows * spacing, t.length);
      EXPECT_NEAR(tf.offset, 0.5 * (t.length - (tf.n_rows - 1) * spacing), 1e-12);
      const int n_m = w.mesh.n_matrix_particles();
      for (int k = 0; k < w.mesh.n_fibre_particles(); ++k) {
        const double z = w.mesh.X0(2, n_m + k);
        EXPECT_GE(z, 0.0);
        EXPECT_LE(z, t.length);
        const double row = (w.fibre_uv[static_cast<std::size_t>(k)].y() - tf.offset) / spacing;
        EXPECT_NEAR(row, std::round(row), 1e-9) << "fibre particle " << k << " off its row";
      }
      EXPECT_EQ(w.n_clamped, 0);
      for (const auto& family : w.mesh.topology.fibre_families)
        for (const auto& b : family.bonds) { // flat bond = the diamond side
          const Eigen::Vector2d d = w.fibre_uv[static_cast<std::size_t>(b[1] - n_m)] -
                                    w.fibre_uv[static_cast<std::size_t>(b[0] - n_m)];
          EXPECT_NEAR(std::abs(d.y()), spacing, 1e-9);
        }
      for (const char* end : {"z_min", "z_max"})
        for (int p : w.mesh.topology.groups.at(end))
          EXPECT_LT(p, n_m) << end << " holds a fibre particle";
      if (level == 0)
        std::printf("table 1, alpha %2.0f, lattice end rows: %d fibre particles, %d rows, end "
                    "strips %.4f mm\n",
                    alpha, w.mesh.n_fibre_particles(), tf.n_rows, tf.offset);
  });
}

// EndRows::cut: the lattice rows of EndRows::lattice, and every fibre continued from the last
// row to the end plane in a bond of the same direction and width. So each fibre spans the tube
// exactly: the flat lengths of a family's bonds sum to n_around L / cos(alpha) (n_around fibres of
// the family, each of length L / cos(alpha)), and the fibre volume is that of a wall fully covered
// by fibres (lattice: short by the two end strips).
TEST(MeshTube, CutEndRowsContinueEveryFibreToTheEndPlanes) {
  for_each_table1_tube(FibreConfig::EndRows::cut, [](int level, double alpha,
                                                     const GeometryConfig& g,
                                                     const FibreConfig& f) {
      FibreConfig fl = f;
      fl.end_rows = FibreConfig::EndRows::lattice;
      const FlatWall w = make_tube_flat(g, f), wl = make_tube_flat(g, fl);
      const TubeLattice t = tube_lattice(g);
      const TubeFibres tf = tube_fibres(g, f);
      const double a = alpha * pi / 180.0;
      ASSERT_GT(tf.offset, 0.0); // not a whole number of rows: there is something to cut
      const int n_m = w.mesh.n_matrix_particles();
      EXPECT_EQ(w.n_clamped, 0);
      // the lattice's particles plus one per fibre and end (2 families x n_around x 2 ends)
      EXPECT_EQ(w.mesh.n_fibre_particles(), wl.mesh.n_fibre_particles() + 4 * tf.n_around);
      int on_planes = 0;
      for (int k = 0; k < w.mesh.n_fibre_particles(); ++k) {
        const double z = w.mesh.X0(2, n_m + k);
        EXPECT_GE(z, 0.0);
        EXPECT_LE(z, t.length);
        on_planes += z == 0.0 || z == t.length;
      }
      EXPECT_EQ(on_planes, 4 * tf.n_around);
      for (const auto& family : w.mesh.topology.fibre_families) {
        double length = 0.0;
        for (const auto& b : family.bonds) {
          Eigen::Vector2d d = w.fibre_uv[static_cast<std::size_t>(b[1] - n_m)] -
                              w.fibre_uv[static_cast<std::size_t>(b[0] - n_m)];
          d.x() -= t.circumference * std::round(d.x() / t.circumference);
          EXPECT_NEAR(std::abs(d.x()) / std::abs(d.y()), std::tan(a), 1e-9) << "bond turned";
          length += d.norm();
        }
        EXPECT_NEAR(length, tf.n_around * t.length / std::cos(a), 1e-9 * length) << family.name;
      }
      if (level == 0)
        std::printf("table 1, alpha %2.0f, cut end rows: %d fibre particles (lattice %d)\n",
                    alpha, w.mesh.n_fibre_particles(), wl.mesh.n_fibre_particles());
  });
}
