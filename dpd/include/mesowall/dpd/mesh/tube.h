#pragma once
/// @file tube.h
/// @brief Cylindrical wall (tube axis z, mid-surface radius R, open ends): triangulated matrix,
/// periodic around θ, with a ±α diamond fibre lattice (conventions §3 "Meshes"; docs/meshes.md).

#include <mesowall/dpd/mesh/flat_wall.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

namespace mesowall::dpd::mesh {

/// The matrix lattice a tube geometry resolves to.
struct TubeLattice {
  int n_theta = 0;     ///< particles per ring, round(2πR / l0) at level 0, times 2^refinement
  int n_rings = 0;     ///< rings (n_z spacings + 1)
  double a = 0.0;      ///< flat circumferential spacing 2πR / n_theta (arc length, mm)
  double s = 0.0;      ///< ring spacing a √3/2 (mm): flat triangles exactly equilateral
  double length = 0.0; ///< actual tube length (n_rings - 1) s: the request rounded (mm)
  double circumference = 0.0; ///< 2πR (mm)
};

/// The fibre lattice a tube resolves to.
struct TubeFibres {
  int n_around = 0;    ///< whole diamonds around the circumference
  int n_rows = 0;      ///< rows of diamond vertices
  double side = 0.0;   ///< diamond side (mm)
  double offset = 0.0; ///< z of the exact first row before the end rows are snapped to z = 0, L
};

/// Resolves the matrix lattice (throws std::runtime_error on invalid input).
TubeLattice tube_lattice(const GeometryConfig& g);
/// Resolves the fibre lattice for a tube (layout none: all zero).
TubeFibres tube_fibres(const GeometryConfig& g, const FibreConfig& f);

/// Tube wall mesh: matrix ring j, particle i has index j n_theta + i at θ = 2π (i + (j mod 2)/2)
/// / n_theta, z = j s; fibre particles follow. Groups "z_min", "z_max".
WallMesh make_tube(const GeometryConfig& g, const FibreConfig& f);

/// As make_tube, with the flat parametrisation (u = Rθ, v = z) and the exact fibre lattice.
FlatWall make_tube_flat(const GeometryConfig& g, const FibreConfig& f);

} // namespace mesowall::dpd::mesh

namespace mesowall::dpd {
using mesh::make_tube;
}
