#pragma once
/// @file sheet.h
/// @brief Planar rectangular wall in z = 0 (width along x, length along y): triangulated matrix
/// with straight edges and a ±α diamond fibre lattice, α from the y axis (docs/meshes.md).

#include <mesowall/dpd/mesh/flat_wall.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

namespace mesowall::dpd::mesh {

/// The matrix lattice a sheet geometry resolves to.
struct SheetLattice {
  int n_x = 0;         ///< edge lengths across the width: round(width / l0) at level 0, x 2^r
  int n_rows = 0;      ///< rows along y: n_y + 1, n_y = round(length / s) rounded to even
  double a = 0.0;      ///< row spacing of particles along x = l0 / 2^r (mm)
  double s = 0.0;      ///< row spacing along y, a √3/2 (mm)
  double width = 0.0;  ///< actual width n_x a (mm)
  double length = 0.0; ///< actual length (n_rows - 1) s (mm)
};

/// The fibre lattice a sheet resolves to.
struct SheetFibres {
  int n_rows = 0;    ///< rows of diamond vertices: an even number of spacings fills the length
  double side = 0.0; ///< diamond side (mm)
};

/// Resolves the matrix lattice (throws std::runtime_error on invalid input).
SheetLattice sheet_lattice(const GeometryConfig& g);
/// Resolves the fibre lattice for a sheet (layout none: all zero).
SheetFibres sheet_fibres(const GeometryConfig& g, const FibreConfig& f);

/// Sheet wall mesh on [0, width] x [0, length] (actual sizes of sheet_lattice()), matrix
/// particles row by row (increasing y, then x), fibre particles after them.
/// Groups "x_min", "x_max", "y_min", "y_max" (matrix and fibre particles on each edge).
WallMesh make_sheet(const GeometryConfig& g, const FibreConfig& f);

/// As make_sheet, with the flat parametrisation (u = x, v = y) and the exact fibre lattice.
FlatWall make_sheet_flat(const GeometryConfig& g, const FibreConfig& f);

} // namespace mesowall::dpd::mesh

namespace mesowall::dpd {
using mesh::make_sheet;
}
