// Sheet meshes (paper table 2): counts, straight edges and groups, α = 30° coincidence, diamond
// geometry, bindings, orientation, Euler characteristic, refinement, generation time.
#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/mesh/sheet.h>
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

using test::fibres;
using test::table2_sheet_geometry;

} // namespace

TEST(MeshSheet, Table2CountsAndGenerationTime) {
  const GeometryConfig g = table2_sheet_geometry();
  struct Row {
    double alpha, l0;
    int paper;
  };
  const int expected[] = {2821, 2503}; // paper: 2822 (30°), 2503 (40°); see docs/meshes.md
  int k = 0;
  for (const Row r : {Row{30, 0.206, 2822}, Row{40, 0.204, 2503}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const WallMesh m = make_sheet(g, fibres(r.alpha, r.l0));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const SheetFibres sf = sheet_fibres(g, fibres(r.alpha, r.l0));
    const SheetLattice s = sheet_lattice(g);
    std::printf("table 2, alpha %2.0f: matrix %d (paper 2879), fibre %d (paper %d), side %.5f "
                "(paper %.3f), sheet %.4f x %.4f, generated in %.2f ms; %s\n",
                r.alpha, m.n_matrix_particles(), m.n_fibre_particles(), r.paper, sf.side, r.l0,
                s.width, s.length, ms, m.summary().c_str());
    EXPECT_EQ(m.n_matrix_particles(), 2879);
    EXPECT_EQ(m.n_fibre_particles(), expected[k++]);
    EXPECT_LE(std::abs(m.n_fibre_particles() - r.paper), 1);
    // Whole rows of diamond vertices fill the length.
    const double rows = s.length / (sf.side * std::cos(r.alpha * pi / 180));
    EXPECT_NEAR(rows, std::round(rows), 1e-12 * rows);
  }
  const SheetLattice s = sheet_lattice(g);
  EXPECT_NEAR(s.width, 49 * 0.206, 1e-12);
  EXPECT_NEAR(s.length, 56 * 0.206 * std::sqrt(3.0) / 2, 1e-12);
}

TEST(MeshSheet, MatrixIsEquilateralInsideWithStraightEdges) {
  const GeometryConfig g = table2_sheet_geometry();
  const WallMesh m = make_sheet(g, fibres(30, 0));
  const SheetLattice s = sheet_lattice(g);
  int n_equilateral = 0, n_half = 0;
  for (const auto& t : m.topology.triangles) {
    const Eigen::Vector3d a = m.X0.col(t[0]), b = m.X0.col(t[1]), c = m.X0.col(t[2]);
    const double area = 0.5 * (b - a).cross(c - a).z();
    EXPECT_GT(area, 0.0); // counter-clockwise seen from +z
    if (std::abs(area - std::sqrt(3.0) / 4 * s.a * s.a) < 1e-12)
      ++n_equilateral;
    else if (std::abs(area - std::sqrt(3.0) / 8 * s.a * s.a) < 1e-12)
      ++n_half;
    else
      ADD_FAILURE() << "triangle of area " << area;
  }
  // Each of the 56 strips: 2 n_x - 1 equilateral triangles plus 2 half triangles at the edges.
  EXPECT_EQ(n_equilateral, 56 * (2 * 49 - 1));
  EXPECT_EQ(n_half, 56 * 2);
  // Total area is the rectangle's.
  double area = 0;
  for (const auto& t : m.topology.triangles)
    area += 0.5 * (m.X0.col(t[1]) - m.X0.col(t[0])).cross(m.X0.col(t[2]) - m.X0.col(t[0])).z();
  EXPECT_NEAR(area, s.width * s.length, 1e-10);
  for (int p = 0; p < m.X0.cols(); ++p)
    EXPECT_EQ(m.X0(2, p), 0.0);
}

TEST(MeshSheet, GroupsAreExactlyTheParticlesOnEachEdge) {
  const GeometryConfig g = table2_sheet_geometry();
  for (double alpha : {30.0, 40.0}) {
    const WallMesh m = make_sheet(g, fibres(alpha, alpha == 40 ? 0.204 : 0));
    const SheetLattice s = sheet_lattice(g);
    const double edge[4] = {0.0, s.width, 0.0, s.length};
    const char* names[4] = {"x_min", "x_max", "y_min", "y_max"};
    for (int e = 0; e < 4; ++e) {
      const auto& grp = m.topology.groups.at(names[e]);
      ASSERT_FALSE(grp.empty()) << names[e];
      std::set<int> in(grp.begin(), grp.end());
      int n_fibre = 0;
      for (int p = 0; p < m.X0.cols(); ++p) {
        const bool on = std::abs(m.X0(e / 2, p) - edge[e]) < 1e-12;
        EXPECT_EQ(on, in.count(p) == 1) << names[e] << " particle " << p;
        n_fibre += on && m.kind[p] == ParticleKind::fibre;
      }
      // y edges: whole fibre rows lie on them; matrix edge rows have n_x + 1 or n_x + 2 points.
      if (e >= 2)
        EXPECT_GT(n_fibre, 30) << names[e];
      if (e < 2) // 57 matrix rows end on each x edge
        EXPECT_EQ(static_cast<int>(grp.size()) - n_fibre, 57) << names[e];
      else
        EXPECT_EQ(static_cast<int>(grp.size()) - n_fibre, 51) << names[e];
    }
    // Nothing outside the rectangle.
    EXPECT_GE(m.X0.row(0).minCoeff(), 0.0);
    EXPECT_LE(m.X0.row(0).maxCoeff(), s.width);
    EXPECT_GE(m.X0.row(1).minCoeff(), 0.0);
    EXPECT_LE(m.X0.row(1).maxCoeff(), s.length);
  }
}

TEST(MeshSheet, FibreLatticeIsWholeSymmetricAndAtAlphaFromY) {
  const GeometryConfig g = table2_sheet_geometry();
  for (double alpha : {30.0, 40.0, 60.0}) {
    const FlatWall w = make_sheet_flat(g, fibres(alpha, 0.0, FibreConfig::Layout::four_fibre));
    const double l = w.fibres.side, a = alpha * pi / 180;
    const double cx = 0.5 * sheet_lattice(g).width, cy = 0.5 * sheet_lattice(g).length;
    // Mirror symmetry about x = W/2 and y = L/2.
    auto has = [&](const Eigen::Vector2d& x) {
      for (const auto& p : w.fibre_uv)
        if ((p - x).norm() < 1e-9)
          return true;
      return false;
    };
    for (std::size_t k = 0; k < w.fibre_uv.size(); k += 7) {
      const Eigen::Vector2d p = w.fibre_uv[k];
      EXPECT_TRUE(has({2 * cx - p.x(), p.y()})) << alpha;
      EXPECT_TRUE(has({p.x(), 2 * cy - p.y()})) << alpha;
    }
    for (const auto& fam : w.fibres.families) {
      for (const auto& b : fam.bonds) {
        const Eigen::Vector2d d = w.fibres.uv[b[1]] - w.fibres.uv[b[0]];
        if (fam.name == "diagonal_plus" || fam.name == "diagonal_minus") {
          EXPECT_NEAR(d.norm(), l, 1e-12 * l);
          EXPECT_NEAR(std::atan2(d.x(), d.y()), fam.name == "diagonal_plus" ? a : -a, 1e-12);
        } else if (fam.name == "circumferential") {
          EXPECT_NEAR(d.y(), 0.0, 1e-12);
          EXPECT_NEAR(d.x(), 2 * l * std::sin(a), 1e-12);
        } else {
          EXPECT_NEAR(d.x(), 0.0, 1e-12);
          EXPECT_NEAR(d.y(), 2 * l * std::cos(a), 1e-12);
        }
      }
    }
    EXPECT_EQ(w.n_clamped, 0);
  }
}

// EndRows::cut: the fibre lattice continued beyond the side edges and cut back to them. Checked
// against the same lattice built wide and clipped to 0 <= x <= W here, bond by bond: each
// family's total fibre length in the sheet is that of the clipped lattice, every fibre particle
// is inside the sheet, and fibre particles lie on both side edges (in the x_min, x_max groups).
TEST(MeshSheet, CutFibresEndOnTheSideEdges) {
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::sheet;
  g.width = g.length = 10.0;
  g.thickness = 0.8;
  g.l0 = 0.5;
  for (const double alpha : {30.0, 42.9707, 77.2}) {
    for (const auto layout : {FibreConfig::Layout::two_fibre, FibreConfig::Layout::four_fibre}) {
      FibreConfig f = fibres(alpha, 0.0, layout);
      f.end_rows = FibreConfig::EndRows::cut;
      const WallMesh m = make_sheet(g, f);
      const SheetLattice s = sheet_lattice(g);
      const SheetFibres sf = sheet_fibres(g, f);
      FibreLatticeParams p;
      p.side = sf.side;
      p.alpha = alpha * pi / 180.0;
      p.n_rows = sf.n_rows;
      p.u_centre = 0.5 * s.width;
      p.half_width = s.width; // reaches far beyond both side edges
      p.four_fibre = layout == FibreConfig::Layout::four_fibre;
      const FibreLattice wide = make_fibre_lattice(p);
      std::map<std::string, double> clipped, in_mesh;
      for (const auto& fam : wide.families)
        for (const auto& b : fam.bonds) {
          Eigen::Vector2d a = wide.uv[b[0]], c = wide.uv[b[1]];
          if (a.x() > c.x())
            std::swap(a, c);
          const double x0 = std::max(a.x(), 0.0), x1 = std::min(c.x(), s.width);
          const double len = (c - a).norm();
          if (c.x() - a.x() < 1e-12 * len) // vertical: in or out
            clipped[fam.name] += (a.x() >= -1e-12 && a.x() <= s.width + 1e-12) ? len : 0.0;
          else if (x1 > x0)
            clipped[fam.name] += len * (x1 - x0) / (c.x() - a.x());
        }
      for (const auto& fam : m.topology.fibre_families)
        for (const auto& b : fam.bonds)
          in_mesh[fam.name] += (m.X0.col(b[1]) - m.X0.col(b[0])).norm();
      ASSERT_EQ(in_mesh.size(), clipped.size()) << alpha;
      for (const auto& [name, len] : clipped)
        EXPECT_NEAR(in_mesh[name], len, 1e-9 * len) << name << " alpha " << alpha;
      int on_edge[2] = {0, 0};
      for (int q = m.n_matrix_particles(); q < m.X0.cols(); ++q) {
        EXPECT_GE(m.X0(0, q), 0.0);
        EXPECT_LE(m.X0(0, q), s.width);
        on_edge[0] += m.X0(0, q) == 0.0;
        on_edge[1] += m.X0(0, q) == s.width;
      }
      EXPECT_GT(on_edge[0], 10) << alpha;
      EXPECT_EQ(on_edge[0], on_edge[1]) << alpha; // mirror-symmetric
    }
  }
}

TEST(MeshSheet, Alpha30FibresCoincideWithInteriorLatticeVertices) {
  const GeometryConfig g = table2_sheet_geometry();
  const WallMesh m = make_sheet(g, fibres(30, 0));
  std::set<int> vertices;
  for (const auto& b : m.topology.bindings) {
    int v = -1;
    for (int k = 0; k < 3; ++k)
      if (b.bary[k] == 1.0)
        v = m.topology.triangles[b.triangle][k];
    ASSERT_GE(v, 0);
    EXPECT_EQ((m.X0.col(b.particle) - m.X0.col(v)).norm(), 0.0);
    vertices.insert(v);
  }
  EXPECT_EQ(vertices.size(), m.topology.bindings.size());
  // The matrix vertices without a fibre particle are the 58 half-step edge points (2 per row in
  // the 29 even rows).
  EXPECT_EQ(m.n_matrix_particles() - static_cast<int>(vertices.size()), 58);
}

TEST(MeshSheet, BindingsReproduceFibrePositions) {
  const GeometryConfig g = table2_sheet_geometry();
  const FlatWall w = make_sheet_flat(g, fibres(40, 0.204, FibreConfig::Layout::four_fibre));
  const WallMesh& m = w.mesh;
  for (std::size_t k = 0; k < m.topology.bindings.size(); ++k) {
    const Binding& b = m.topology.bindings[k];
    EXPECT_GE(b.bary.minCoeff(), 0.0);
    EXPECT_LE(b.bary.maxCoeff(), 1.0);
    EXPECT_NEAR(b.bary.sum(), 1.0, 1e-14);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
      x += b.bary[c] * m.X0.col(m.topology.triangles[b.triangle][c]);
    EXPECT_NEAR((x - m.X0.col(b.particle)).norm(), 0.0, 1e-13);
    // Flat sheet: the position is the lattice vertex itself.
    EXPECT_NEAR((m.X0.col(b.particle).head<2>() - w.fibres.uv[w.fibre_vertex[k]]).norm(), 0.0,
                1e-12);
  }
}

TEST(MeshSheet, TopologyIsADisc) {
  const GeometryConfig g = table2_sheet_geometry();
  const WallMesh m = make_sheet(g, fibres(40, 0.204));
  const test::SurfaceCounts s = test::surface_counts(m);
  EXPECT_LE(s.max_edge_use, 2);
  EXPECT_EQ(s.n_edges, static_cast<int>(m.topology.matrix_edges.size()));
  const int V = m.n_matrix_particles(), E = s.n_edges;
  const int F = static_cast<int>(m.topology.triangles.size());
  EXPECT_EQ(V - E + F, 1); // Euler characteristic of a disc
  // Boundary: 2 x 56 vertical segments, and the top/bottom rows (51 points: 50 segments).
  EXPECT_EQ(s.n_boundary_edges, 2 * 56 + 2 * 50);
  // Every particle is in a triangle (matrix) or bound (fibre).
  std::vector<int> seen(m.X0.cols(), 0);
  for (const auto& t : m.topology.triangles)
    for (int v : t)
      seen[v] = 1;
  for (const auto& b : m.topology.bindings)
    seen[b.particle] += 2;
  for (int p = 0; p < m.X0.cols(); ++p)
    EXPECT_EQ(seen[p], m.kind[p] == ParticleKind::matrix ? 1 : 2) << p;
}

TEST(MeshSheet, RefinementQuadruplesTheParticles) {
  GeometryConfig g = table2_sheet_geometry();
  const FibreConfig f = fibres(40, 0.204);
  int prev_m = 0, prev_f = 0;
  for (int r = 0; r <= 2; ++r) {
    g.refinement = r;
    const auto t0 = std::chrono::steady_clock::now();
    const FlatWall w = make_sheet_flat(g, f);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("sheet refinement %d: %s, %.1f ms\n", r, w.mesh.summary().c_str(), ms);
    EXPECT_EQ(w.n_clamped, 0);
    EXPECT_NEAR(sheet_lattice(g).width, sheet_lattice(table2_sheet_geometry()).width, 1e-12);
    EXPECT_NEAR(sheet_lattice(g).length, sheet_lattice(table2_sheet_geometry()).length, 1e-12);
    if (r > 0) {
      const double qm = double(w.mesh.n_matrix_particles()) / prev_m;
      const double qf = double(w.mesh.n_fibre_particles()) / prev_f;
      EXPECT_GT(qm, 3.8);
      EXPECT_LT(qm, 4.0);
      EXPECT_GT(qf, 3.8);
      EXPECT_LT(qf, 4.05);
    }
    prev_m = w.mesh.n_matrix_particles();
    prev_f = w.mesh.n_fibre_particles();
  }
}

TEST(MeshSheet, PaperMeshReportListsAllTables) {
  const std::string report = paper_mesh_report();
  std::printf("%s", report.c_str());
  for (const auto& m : paper_meshes())
    EXPECT_NE(report.find(m.name), std::string::npos);
  // The recommended table-2 sizes are the actual sizes of the lattice (no rounding left).
  for (const auto& m : paper_meshes())
    if (m.geometry.kind == GeometryConfig::Kind::sheet) {
      EXPECT_NEAR(sheet_lattice(m.geometry).width, m.geometry.width, 1e-3);
      EXPECT_NEAR(sheet_lattice(m.geometry).length, m.geometry.length, 1e-3);
    } else {
      EXPECT_NEAR(tube_lattice(m.geometry).length, m.geometry.length, 1e-3);
    }
}
