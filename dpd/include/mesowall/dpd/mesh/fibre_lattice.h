#pragma once
/// @file fibre_lattice.h
/// @brief Flat (unrolled) collagen lattices: ±α diamonds of side l0, optionally with their
/// horizontal (circumferential) and vertical (axial) diagonals (conventions §3.9, §3.4).
///
/// Coordinates are (u, v): u across (x on a sheet, arc length Rθ on a tube), v along the axis
/// (y on a sheet, z on a tube). Diamond vertices lie on rows v_j = v0 + j l0 cos α; in row j the
/// vertices sit at u = u_centre + m h/2 with h = 2 l0 sin α and m ≡ j (mod 2), so row 0 carries
/// the vertex at u_centre. A "+α" bond goes from (j, m) to (j+1, m+1): direction
/// (sin α, cos α), i.e. α from the v axis.

#include <mesowall/dpd/topology.h>

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace mesowall::dpd::mesh {

/// Parameters of a flat diamond lattice.
struct FibreLatticeParams {
  double side = 1.0;           ///< diamond side l0 (mm)
  double alpha = 0.5235987756; ///< fibre angle from the v axis (rad), 0 < α < π/2
  int n_rows = 2;              ///< number of vertex rows (row spacing l0 cos α)
  double v0 = 0.0;             ///< v of row 0
  bool periodic = false;       ///< periodic in u (tube)
  int n_around = 0;            ///< periodic: diamonds around the period (period = n_around h)
  double u_centre = 0.0;       ///< u of the vertex (0, 0)
  double half_width = 0.0;     ///< non-periodic: keep vertices with |u - u_centre| <= half_width
  bool four_fibre = false;     ///< add the circumferential and axial diagonals
};

/// A flat diamond lattice: vertices and bonds by family (local vertex indices).
struct FibreLattice {
  double side = 0.0;                 ///< diamond side l0 (mm)
  double alpha = 0.0;                ///< rad
  double h = 0.0;                    ///< horizontal diagonal 2 l0 sin α (mm)
  double row_spacing = 0.0;          ///< l0 cos α (mm)
  double period = 0.0;               ///< u period (periodic lattices), else 0
  std::vector<Eigen::Vector2d> uv;   ///< vertex (u, v)
  std::vector<int> row;              ///< vertex row index j
  std::vector<FibreFamily> families; ///< diagonal_plus, diagonal_minus[, circumferential, axial]

  /// Number of vertices.
  int size() const { return static_cast<int>(uv.size()); }
};

/// Builds the lattice. Bonds whose end vertex is absent (trimmed, or beyond the last row) are
/// omitted. d_f0 per bond: l0 sin 2α (diamond sides), l0 cos α (circumferential), l0 sin α
/// (axial), eq. A10 and conventions §3. Throws std::runtime_error on invalid parameters.
FibreLattice make_fibre_lattice(const FibreLatticeParams& p);

/// Cuts the lattice back to a boundary: vertices with beyond(v) are not kept; a bond from a kept
/// vertex to one beyond ends instead at a new vertex crossing(in, out) on the boundary (same
/// family and d_f0, shorter rest length: the fibre spring's force depends only on the stretch,
/// its volume d_f0 l0 h0 on its length; the new vertex takes the outer vertex's row); bonds wholly
/// beyond, and bonds from a vertex on the boundary (on_boundary(in)) outwards, are dropped. Used
/// by the tube's end planes and the sheet's side edges (FibreConfig::EndRows::cut).
void cut_lattice(FibreLattice& lat, std::vector<bool>& keep,
                 const std::function<bool(int)>& beyond,
                 const std::function<bool(int)>& on_boundary,
                 const std::function<Eigen::Vector2d(int in, int out)>& crossing);

/// Tube diamond side (conventions §3 "Meshes"): the length closest to `requested` for which
/// N = 2πR / (2 l0 sin α) is a whole number (N >= 1, written to `n_around`).
double tube_fibre_side(double radius, double alpha, double requested, int* n_around);

} // namespace mesowall::dpd::mesh
