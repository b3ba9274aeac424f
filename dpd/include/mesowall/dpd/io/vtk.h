#pragma once
/// @file vtk.h
/// @brief ParaView output of the DPD wall (ASCII VTK XML, read by VTK's own XML readers):
/// particles as VTU vertices, bonds as VTP lines, the matrix surface as VTP triangles with the
/// local stretches and the membrane stress, and .pvd collections over load steps. Scenes with
/// more than one layer also write the surface as a .vtm multiblock with one block per layer.
/// docs/outputs.md lists every file and array.

#include <mesowall/dpd/scene.h>

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace mesowall::dpd {

/// Particles of a scene: points x, point data "thickness" (mm), "kind" (0 matrix, 1 fibre),
/// "layer", "displacement" (mm, x - X0) and "force" (mN, vector of Particles::f).
void write_particles_vtu(const std::string& path, const Scene& scene);

/// Bonds of a scene as lines: matrix edges (kind 0) and fibre bonds (kind 1 + family), cell data
/// "kind", "stretch" (l / reference l) and "force" (mN, the tension dU/dl of the bond: fibre bonds
/// from FibreSprings::tension, matrix edges from the neo-Hookean spring k_e l or the WLC-POW spring
/// law; NaN where the scene has no such term).
void write_bonds_vtp(const std::string& path, const Scene& scene);

/// Per-triangle fields of the matrix surface (mesh.topology.triangles order).
///
/// Kinematics of the linear map of each triangle from its reference to its current shape:
/// area stretch A/A0, principal in-plane stretches lambda_1 >= lambda_2 (square roots of the
/// eigenvalues of the 2x2 right Cauchy-Green tensor in the triangle's plane; lambda_1 lambda_2 =
/// A/A0) and the current direction of lambda_1. Thickness: the scene's h_t (h_t0 A0/A).
///
/// Stress: the per-particle virials V_i of the wall's internal terms (matrix, fibres, binding;
/// ForceTerm::for_each_element_virial, each element's virial split equally over its particles and
/// rotated from the element's tangent plane into each particle's; the inter-layer bonds are left
/// out), a fibre particle's share handed to the vertices of its binding triangle with the
/// barycentric weights; each vertex's membrane tension N_i = -V_i / A_i with A_i one third of the
/// current area of its triangles; a triangle's N the mean of its vertices' (rotated into the
/// triangle's plane; symmetric part), its Cauchy stress sigma = N / h_t. In a homogeneous state of
/// a regular lattice this is the Cauchy-Born stress of SPEC §4.3 (tested against the neo-Hookean
/// membrane). On the faceted tube the hoop tension is low by a second-order discretization error:
/// -3.1 % at the table-1 N = 20 particles per ring, -0.8 % at N = 40 (the pressurised tube's hoop
/// balance, tested).
struct SurfaceFields {
  Eigen::VectorXd area_stretch;           ///< A / A0
  Eigen::VectorXd thickness;              ///< h_t (mm)
  Eigen::VectorXd stretch_1, stretch_2;   ///< principal in-plane stretches, lambda_1 >= lambda_2
  std::vector<Eigen::Vector3d> direction_1; ///< current unit direction of lambda_1
  std::vector<Eigen::Matrix3d> tension;   ///< membrane tension N (mN/mm), global frame
  std::vector<Eigen::Matrix3d> stress;    ///< Cauchy stress N / h_t (kPa), global frame
  Eigen::VectorXd stress_1, stress_2;     ///< principal in-plane stresses (kPa), s_1 >= s_2
  /// Tubes (axis z): stresses along e_theta and e_z at the triangle's centroid (kPa); empty
  /// for sheets.
  Eigen::VectorXd stress_hoop, stress_axial;
};

/// The surface fields of a scene at its current positions.
SurfaceFields surface_fields(const Scene& scene);

/// The matrix surface as VTP polygons (triangles) over all particles' points: cell data
/// "area_stretch", "thickness", "stretch_1", "stretch_2", "stretch_direction_1", "tension" and
/// "stress" (9-component tensors), "stress_1", "stress_2", tubes "stress_hoop" and
/// "stress_axial", and "layer"; point data "displacement". `layer` >= 0 writes only the
/// triangles of that layer (a triangle's layer is that of its first vertex).
void write_surface_vtp(const std::string& path, const Scene& scene, int layer = -1);

/// A .vtm multiblock of the given files, one block per entry, named by `names`.
void write_multiblock_vtm(const std::string& path, const std::vector<std::string>& files,
                          const std::vector<std::string>& names);

/// A .pvd collection: (time, file) entries written as a ParaView "Collection".
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  /// Adds a dataset (file path relative to the .pvd) at a time value.
  void add(double time, const std::string& file) { entries_.push_back({time, file}); }
  /// Writes (rewrites) the .pvd file.
  void write() const;

 private:
  struct Entry {
    double time;
    std::string file;
  };
  std::string path_;
  std::vector<Entry> entries_;
};

/// Writes particles_NNNN.vtu, bonds_NNNN.vtp and surface_NNNN.vtp (with layers:
/// surface_NNNN.vtm and surface_NNNN_layerL.vtp) per call into a directory (created if missing)
/// and keeps particles.pvd, bonds.pvd and surface.pvd up to date (the "time" of a step is the
/// load value).
class VtkSeriesWriter {
 public:
  explicit VtkSeriesWriter(std::string directory);
  /// Writes step number `count()` at load value `time`.
  void write(const Scene& scene, double time);
  int count() const { return count_; }
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  PvdSeries particles_, bonds_, surface_;
  int count_ = 0;
};

} // namespace mesowall::dpd
