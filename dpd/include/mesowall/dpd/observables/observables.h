#pragma once
/// @file observables.h
/// @brief Measurements of conventions §3 "Measurement": the one place that defines the measurement
/// regions (middle third of a tube, middle half of each sheet edge).

#include <mesowall/dpd/particles.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/wall_mesh.h>

#include <vector>

namespace mesowall::dpd {

/// The matrix particles of a tube grouped by ring (equal reference z), and the middle third.
struct TubeRegions {
  std::vector<std::vector<int>> rings;    ///< matrix particles per ring, rings by increasing Z
  std::vector<double> ring_z0;            ///< reference z of each ring (mm)
  int first_middle = 0, last_middle = -1; ///< rings with Z in [z_min + L/3, z_max - L/3]
  std::vector<int> middle;                ///< matrix particles of the middle rings
  double reference_radius = 0.0;          ///< mean reference radius of `middle` (mm)
  double z_min0 = 0.0, z_max0 = 0.0;      ///< reference extent (mm)
};

/// Builds the regions of a tube mesh (rings from the reference z of the matrix particles,
/// tolerance 1e-9 of the length).
TubeRegions tube_regions(const WallMesh& mesh);

/// Tube measurements (conventions §3, §6).
struct TubeObservables {
  double lambda_theta = 0.0;   ///< mean radius of the middle third / its reference radius
  double lambda_z = 0.0;       ///< (z of last middle ring - z of first) / reference distance
  double r_mid = 0.0;          ///< mean radius of the middle third (mm)
  double thickness = 0.0;      ///< mean current thickness of the middle third (mm)
  double r_in = 0.0;           ///< r_mid - h/2 (mm)
  double outer_diameter = 0.0; ///< 2 (r_mid + h/2) (mm)
};

/// Measures a tube; `thickness` is Particles::thickness (current).
TubeObservables measure_tube(const TubeRegions& regions, const Positions& x,
                             const Eigen::VectorXd& thickness);

/// Axial reaction on a particle group: -sum of the z components of the (constraint-free) forces f
/// on the group (mN), i.e. the force the grip exerts on the wall, positive in tension at z_max.
double axial_reaction(const std::vector<int>& group, const Positions& f);

/// Axial force transmitted through the tube's cross-section at reference height z_cut (mN,
/// positive in tension): minus the z sum of the internal (is_internal() terms) forces on the
/// particles with reference z above z_cut. This is the wall resultant 2 pi r_mid h sigma_zz of the
/// membrane at that section; unlike the end-ring reaction it includes the axial pressure load on
/// the part of the wall between the section and the end (end effects change the end radius).
double section_axial_force(const Scene& scene, double z_cut);

/// The reference height halfway between the middle ring of the tube and the ring above it (mm).
double middle_section_z(const TubeRegions& regions);

/// The matrix particles on the middle half of each sheet edge.
struct SheetRegions {
  std::vector<int> x_min, x_max, y_min, y_max; ///< middle half of each edge (matrix only)
  double width0 = 0.0, length0 = 0.0;          ///< reference edge-to-edge distances (mm)
};

/// Builds the sheet regions from the groups "x_min", "x_max", "y_min", "y_max".
SheetRegions sheet_regions(const WallMesh& mesh);

/// Sheet measurements.
struct SheetObservables {
  double lambda_x = 0.0;  ///< (mean x of x_max middle half - mean x of x_min middle half) / width0
  double lambda_y = 0.0;  ///< same along y / length0
  double thickness = 0.0; ///< mean current thickness of the matrix particles of the middle half
                          ///< of the sheet (|X - Xc| < W/4, |Y - Yc| < L/4) (mm)
};

/// Measures a sheet.
SheetObservables measure_sheet(const SheetRegions& regions, const WallMesh& mesh,
                               const Positions& x, const Eigen::VectorXd& thickness);

} // namespace mesowall::dpd
