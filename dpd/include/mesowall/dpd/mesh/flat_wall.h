#pragma once
/// @file flat_wall.h
/// @brief A wall mesh together with its flat (unrolled) parametrisation: what the sheet and tube
/// generators build internally, exposed for tests, diagnostics and the four-fibre / peel scenes.

#include <mesowall/dpd/mesh/fibre_lattice.h>
#include <mesowall/dpd/wall_mesh.h>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace mesowall::dpd::mesh {

/// The matrix of a wall in flat coordinates (u, v) plus its embedding in 3D.
struct FlatMatrix {
  std::vector<Eigen::Vector2d> uv; ///< per matrix particle, u in [0, period) if periodic
  std::vector<Eigen::Vector3d> X;  ///< per matrix particle, 3D reference position
  std::vector<Triangle> triangles; ///< counter-clockwise in (u, v)
  double period = 0.0;             ///< u period (tube circumference), 0 for a sheet
  double edge = 1.0;               ///< typical edge length (bucket size of the locator)

  /// Corners of triangle t in flat coordinates, unwrapped across the periodic seam.
  std::array<Eigen::Vector2d, 3> corners(int t) const;
};

/// A generated wall with the data behind it.
struct FlatWall {
  WallMesh mesh;                         ///< what make_sheet / make_tube return
  FlatMatrix matrix;                     ///< flat matrix
  FibreLattice fibres;                   ///< flat lattice before trimming/snapping (after any cut)
  std::vector<Eigen::Vector2d> fibre_uv; ///< flat position of each fibre particle (after snapping)
  std::vector<int> fibre_vertex;         ///< lattice vertex of each fibre particle
  int n_clamped = 0;                     ///< fibre particles found outside and clamped
};

/// Assembles matrix + fibres into a WallMesh: matrix particles first (in FlatMatrix order), fibre
/// particles next, bound to the flat triangle containing `fibre_uv[k]` (barycentric coordinates;
/// reference position = the barycentric point of the 3D flat triangle, so the binding rest
/// distance is zero). `keep[v]` selects lattice vertices, `fibre_uv` their (possibly snapped)
/// positions. Thickness h0 = H everywhere. Groups are left to the caller.
FlatWall assemble_flat_wall(FlatMatrix matrix, FibreLattice fibres, const std::vector<bool>& keep,
                            const std::vector<Eigen::Vector2d>& fibre_uv, double thickness);

/// Unique matrix edges of a triangle list, each (min, max), sorted.
std::vector<Bond> edges_of(const std::vector<Triangle>& triangles);

} // namespace mesowall::dpd::mesh
