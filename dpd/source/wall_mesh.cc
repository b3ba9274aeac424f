#include <mesowall/dpd/wall_mesh.h>

#include <algorithm>
#include <sstream>

namespace mesowall::dpd {

int WallMesh::n_matrix_particles() const {
  return static_cast<int>(std::count(kind.begin(), kind.end(), ParticleKind::matrix));
}

int WallMesh::n_fibre_particles() const {
  return static_cast<int>(std::count(kind.begin(), kind.end(), ParticleKind::fibre));
}

std::string WallMesh::summary() const {
  std::size_t n_fibre_bonds = 0;
  for (const auto& family : topology.fibre_families)
    n_fibre_bonds += family.bonds.size();
  std::ostringstream s;
  s << "matrix particles " << n_matrix_particles() << ", fibre particles " << n_fibre_particles()
    << ", triangles " << topology.triangles.size() << ", matrix edges "
    << topology.matrix_edges.size() << ", fibre bonds " << n_fibre_bonds << ", bindings "
    << topology.bindings.size();
  return s.str();
}

} // namespace mesowall::dpd
