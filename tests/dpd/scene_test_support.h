#pragma once
/// @file scene_test_support.h
/// @brief Test-only configurations of the paper's scenes (conventions §5): the table-1 tube and the
/// table-2 sheet lattice, so that the tests share one definition of their parameters instead of
/// repeating them. Only inputs (geometry, material, solver tolerance); each test adds its load path
/// and what it varies. Plus edge counts of a generated surface for the mesh topology tests.

#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::dpd::test {

/// Table-1 material (paper fig. 3, conventions §5): matrix shear modulus (kPa), fibre k1 (kPa), k2.
constexpr double table1_mu0 = 7.64, table1_k1 = 996.6, table1_k2 = 524.6;

/// Geometry of the table-1 tube: R = 4.745 mm, H = 0.43 mm, matrix l0 = 1.485 mm, length
/// 15.4917 mm (12 ring spacings of the 20-particle ring: 260 matrix particles).
inline GeometryConfig table1_tube_geometry() {
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::tube;
  g.radius = 4.745;
  g.thickness = 0.43;
  g.l0 = 1.485;
  g.length = 15.4917;
  return g;
}

/// Geometry of a table-2 sheet lattice (matrix l0 = 0.206 mm, H = 0.5 mm) of size x size mm.
inline GeometryConfig table2_sheet_geometry(double size = 10.0) {
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::sheet;
  g.width = size;
  g.length = size;
  g.thickness = 0.5;
  g.l0 = 0.206;
  return g;
}

/// Fibre layout at alpha_deg with requested diamond side l0 (<= 0: from the matrix l0); no law.
inline FibreConfig fibres(double alpha_deg, double l0,
                          FibreConfig::Layout layout = FibreConfig::Layout::two_fibre) {
  FibreConfig f;
  f.layout = layout;
  f.alpha_deg = alpha_deg;
  f.l0 = l0;
  return f;
}

/// A two-fibre scene on geometry g with the paper's table-1/2 material: fibre families at ±30°
/// (from the tube axis / the sheet's y axis) with requested diamond side fibre_l0,
/// k1 = 996.6 kPa, k2 = 524.6; the given matrix model with mu0 = 7.64 kPa (wlc_pow:
/// l_max/l0 = 5, m = 2); Newton to a relative force residual of 1e-8. No load path.
inline SceneConfig two_fibre_scene(const std::string& name, const GeometryConfig& g,
                                   double fibre_l0, MatrixConfig::Model model) {
  SceneConfig c;
  c.name = name;
  c.geometry = g;
  c.fibres.layout = FibreConfig::Layout::two_fibre;
  c.fibres.alpha_deg = 30.0;
  c.fibres.l0 = fibre_l0;
  c.fibres.diagonal = {table1_k1, table1_k2};
  c.matrix.model = model;
  c.matrix.mu0 = table1_mu0;
  c.matrix.l_max_ratio = 5.0;
  c.matrix.pow_exponent = 2.0;
  c.solver.method = SolverConfig::Method::newton;
  c.solver.force_tolerance = 1e-8;
  return c;
}

/// Load path 0, dP, 2 dP, ..., n dP (kPa) of luminal pressure, open ends.
inline std::vector<LoadStep> pressure_ramp(int n, double dP_kPa) {
  std::vector<LoadStep> path(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k)
    path[static_cast<std::size_t>(k)].pressure_kPa = dP_kPa * k;
  return path;
}

/// The table-1 alpha = 30° tube scene (requested diamond side 1.484 mm, the table's for 30°).
inline SceneConfig table1_tube(const std::string& name, MatrixConfig::Model model) {
  return two_fibre_scene(name, table1_tube_geometry(), 1.484, model);
}

/// A size x size mm sheet of the table-2 alpha = 30° lattice (matrix and fibre l0 = 0.206 mm).
inline SceneConfig table2_sheet(const std::string& name, MatrixConfig::Model model,
                                double size = 2.0) {
  return two_fibre_scene(name, table2_sheet_geometry(size), 0.206, model);
}

/// Edge counts of a mesh's matrix surface, counted from its triangles alone (independent of the
/// mesh's own edge list).
struct SurfaceCounts {
  int n_edges = 0;          ///< distinct triangle edges
  int n_boundary_edges = 0; ///< edges of exactly one triangle
  int max_edge_use = 0;     ///< largest number of triangles sharing an edge (2 on a manifold)
};

/// Counts the edges of m's triangles (SurfaceCounts).
inline SurfaceCounts surface_counts(const WallMesh& m) {
  std::map<std::pair<int, int>, int> use;
  for (const auto& t : m.topology.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  SurfaceCounts s;
  s.n_edges = static_cast<int>(use.size());
  for (const auto& [e, n] : use) {
    s.max_edge_use = std::max(s.max_edge_use, n);
    s.n_boundary_edges += n == 1;
  }
  return s;
}

/// The table-1 tube geometry with the matrix only (no fibres) and one unloaded step: the
/// smallest config on which a scene decides whether to hold an optional matrix term.
inline SceneConfig matrix_only_table1_tube() {
  SceneConfig c;
  c.geometry = table1_tube_geometry();
  c.fibres.layout = FibreConfig::Layout::none;
  c.load_path.push_back(LoadStep{});
  return c;
}

/// True if the scene holds a term of this name.
inline bool has_term(const Scene& scene, const std::string& name) {
  return std::any_of(scene.terms.begin(), scene.terms.end(),
                     [&](const auto& t) { return t->name() == name; });
}

} // namespace mesowall::dpd::test
