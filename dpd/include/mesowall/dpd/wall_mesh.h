#pragma once
/// @file wall_mesh.h
/// @brief What a mesh generator (mesh/) returns: a reference configuration plus topology.

#include <mesowall/dpd/particles.h>
#include <mesowall/dpd/topology.h>

#include <string>

namespace mesowall::dpd {

/// Reference (stress-free) configuration of a wall and its connectivity.
struct WallMesh {
  Positions X0;                    ///< reference positions (mm), matrix particles first
  std::vector<ParticleKind> kind;  ///< per particle
  std::vector<std::uint8_t> layer; ///< per particle (0 unless a multi-layer scene)
  Eigen::VectorXd h0;              ///< reference thickness per particle (mm)
  Eigen::VectorXd triangle_h0;     ///< reference thickness per triangle (mm)
  Topology topology;

  int n_matrix_particles() const;
  int n_fibre_particles() const;
  /// One line for logs: "matrix 260 (table 260), fibre 260 (table 260), triangles ..., bonds ...".
  std::string summary() const;
};

} // namespace mesowall::dpd
