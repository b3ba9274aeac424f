#include <mesowall/dpd/mesh/binding.h>
#include <mesowall/dpd/mesh/flat_wall.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mesowall::dpd::mesh {

std::array<Eigen::Vector2d, 3> FlatMatrix::corners(int t) const {
  std::array<Eigen::Vector2d, 3> c;
  for (int k = 0; k < 3; ++k)
    c[k] = uv[static_cast<std::size_t>(triangles[t][k])];
  if (period > 0.0)
    for (int k = 1; k < 3; ++k) {
      const double du = c[k].x() - c[0].x();
      c[k].x() -= period * std::round(du / period);
    }
  return c;
}

std::vector<Bond> edges_of(const std::vector<Triangle>& triangles) {
  std::vector<Bond> e;
  e.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      e.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

FlatWall assemble_flat_wall(FlatMatrix matrix, FibreLattice fibres, const std::vector<bool>& keep,
                            const std::vector<Eigen::Vector2d>& fibre_uv, double thickness) {
  if (matrix.uv.size() != matrix.X.size())
    throw std::runtime_error("assemble_flat_wall: uv and X sizes differ");
  if (keep.size() != fibres.uv.size() || fibre_uv.size() != fibres.uv.size())
    throw std::runtime_error("assemble_flat_wall: keep / fibre_uv sizes differ from the lattice");
  if (!(thickness > 0.0))
    throw std::runtime_error("assemble_flat_wall: thickness must be positive");

  FlatWall out;
  const int n_m = static_cast<int>(matrix.uv.size());
  std::vector<int> new_index(fibres.uv.size(), -1);
  int n_f = 0;
  for (std::size_t v = 0; v < keep.size(); ++v)
    if (keep[v]) {
      new_index[v] = n_m + n_f++;
      out.fibre_vertex.push_back(static_cast<int>(v));
      out.fibre_uv.push_back(fibre_uv[v]);
    }
  const int n = n_m + n_f;

  WallMesh& mesh = out.mesh;
  mesh.X0.resize(3, n);
  for (int i = 0; i < n_m; ++i)
    mesh.X0.col(i) = matrix.X[static_cast<std::size_t>(i)];
  mesh.kind.assign(static_cast<std::size_t>(n), ParticleKind::matrix);
  mesh.layer.assign(static_cast<std::size_t>(n), 0);
  mesh.h0 = Eigen::VectorXd::Constant(n, thickness);
  mesh.triangle_h0 =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(matrix.triangles.size()), thickness);
  Topology& topo = mesh.topology;
  topo.triangles = matrix.triangles;
  topo.matrix_edges = edges_of(matrix.triangles);

  if (n_f > 0) {
    std::vector<std::array<Eigen::Vector2d, 3>> corners(matrix.triangles.size());
    for (int t = 0; t < static_cast<int>(matrix.triangles.size()); ++t)
      corners[static_cast<std::size_t>(t)] = matrix.corners(t);
    TriangleLocator locator(std::move(corners), matrix.edge, matrix.period);
    for (int k = 0; k < n_f; ++k) {
      const int p = n_m + k;
      const Location loc = locator.locate(out.fibre_uv[static_cast<std::size_t>(k)]);
      if (!loc.inside)
        ++out.n_clamped;
      const Triangle& tri = matrix.triangles[static_cast<std::size_t>(loc.triangle)];
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c)
        if (loc.bary[c] != 0.0)
          x += loc.bary[c] * matrix.X[static_cast<std::size_t>(tri[c])];
      // Exact where the weighted vertices share a coordinate (edges, end planes).
      for (int d = 0; d < 3; ++d) {
        double common = 0.0;
        bool same = true, first = true;
        for (int c = 0; c < 3; ++c) {
          if (loc.bary[c] == 0.0)
            continue;
          const double v = matrix.X[static_cast<std::size_t>(tri[c])][d];
          if (first) {
            common = v;
            first = false;
          } else if (v != common) {
            same = false;
          }
        }
        if (same)
          x[d] = common;
      }
      mesh.X0.col(p) = x;
      mesh.kind[static_cast<std::size_t>(p)] = ParticleKind::fibre;
      topo.bindings.push_back(Binding{p, loc.triangle, loc.bary});
    }
  }
  for (const auto& fam : fibres.families) {
    FibreFamily f;
    f.name = fam.name;
    for (std::size_t b = 0; b < fam.bonds.size(); ++b) {
      const int i = new_index[static_cast<std::size_t>(fam.bonds[b][0])];
      const int j = new_index[static_cast<std::size_t>(fam.bonds[b][1])];
      if (i < 0 || j < 0)
        continue;
      f.bonds.push_back({i, j});
      f.d_f0.push_back(fam.d_f0[b]);
    }
    topo.fibre_families.push_back(std::move(f));
  }
  out.matrix = std::move(matrix);
  out.fibres = std::move(fibres);
  return out;
}

} // namespace mesowall::dpd::mesh
