#include "hinge_geometry.h"

#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd::hinge {

Hinges find_hinges(const WallMesh& mesh, const std::string& term) {
  const auto& tris = mesh.topology.triangles;
  const Eigen::Index n = mesh.X0.cols();
  struct Side {
    int triangle, opposite;
    bool forward; // the triangle holds min -> max in its cyclic order
  };
  std::map<std::pair<int, int>, std::vector<Side>> edges;
  std::vector<double> area(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    for (int a = 0; a < 3; ++a)
      if (v[a] < 0 || v[a] >= n)
        throw std::runtime_error(term + ": triangle " + std::to_string(t) + " has particle index " +
                                 std::to_string(v[a]) + " out of range");
    const Eigen::Vector3d p0 = mesh.X0.col(v[0]), p1 = mesh.X0.col(v[1]), p2 = mesh.X0.col(v[2]);
    area[t] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    if (!(area[t] > 0.0))
      throw std::runtime_error(term + ": triangle " + std::to_string(t) + " has zero reference area");
    for (int k = 0; k < 3; ++k) {
      const int i = v[(k + 1) % 3], j = v[(k + 2) % 3]; // directed edge i -> j of triangle t
      edges[{std::min(i, j), std::max(i, j)}].push_back({static_cast<int>(t), v[k], i < j});
    }
  }
  Hinges h;
  for (const auto& [ij, adj] : edges) {
    if (adj.size() != 2)
      continue; // boundary edge (or a non-manifold one: no hinge)
    if (adj[0].forward == adj[1].forward)
      throw std::runtime_error(term + ": triangles " + std::to_string(adj[0].triangle) + " and " +
                               std::to_string(adj[1].triangle) + " traverse their edge " +
                               std::to_string(ij.first) + "-" + std::to_string(ij.second) +
                               " in the same direction: the mesh is not consistently oriented");
    const Side& first = adj[0].forward ? adj[0] : adj[1];
    const Side& second = adj[0].forward ? adj[1] : adj[0];
    h.v.push_back({ij.first, ij.second, first.opposite, second.opposite});
    h.edge_length2.push_back((mesh.X0.col(ij.second) - mesh.X0.col(ij.first)).squaredNorm());
    h.area_sum.push_back(area[static_cast<std::size_t>(first.triangle)] +
                         area[static_cast<std::size_t>(second.triangle)]);
  }
  return h;
}

std::optional<std::string> degenerate_hinge(const Positions& x,
                                            const std::vector<std::array<int, 4>>& hinges,
                                            const std::string& term) {
  for (std::size_t h = 0; h < hinges.size(); ++h) {
    const auto& v = hinges[h];
    const Eigen::Vector3d e = x.col(v[1]) - x.col(v[0]);
    const Eigen::Vector3d n1 = e.cross(x.col(v[2]) - x.col(v[0]));
    const Eigen::Vector3d n2 = (x.col(v[3]) - x.col(v[0])).cross(e);
    const double scale = e.squaredNorm();
    if (!(n1.norm() > 1e-12 * scale) || !(n2.norm() > 1e-12 * scale) || !std::isfinite(scale)) {
      std::ostringstream s;
      s << term << ": hinge " << h << " (edge " << v[0] << "-" << v[1] << ", opposite particles "
        << v[2] << ", " << v[3] << ") has a degenerate triangle: the dihedral angle is undefined";
      return s.str();
    }
  }
  return std::nullopt;
}

} // namespace mesowall::dpd::hinge
