#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/mesh/tube.h>
#include <mesowall/dpd/mesh/wall.h>

namespace mesowall::dpd::mesh {

WallMesh make_wall(const GeometryConfig& g, const FibreConfig& f) {
  return g.kind == GeometryConfig::Kind::tube ? make_tube(g, f) : make_sheet(g, f);
}

GeometryConfig resolved_geometry(const GeometryConfig& g) {
  GeometryConfig r = g;
  if (g.kind == GeometryConfig::Kind::tube) {
    r.length = tube_lattice(g).length;
  } else {
    const SheetLattice s = sheet_lattice(g);
    r.width = s.width;
    r.length = s.length;
  }
  return r;
}

} // namespace mesowall::dpd::mesh
