#pragma once
/// @file paper_meshes.h
/// @brief The paper's meshes (tables 1-3) as geometry + fibre configurations, and a report of
/// the particle counts generated beside the paper's (docs/meshes.md).

#include <mesowall/dpd/scene_config.h>

#include <string>
#include <vector>

namespace mesowall::dpd::mesh {

/// One paper mesh: the configuration to generate it and the paper's counts.
struct PaperMesh {
  std::string name;        ///< e.g. "table1_alpha50"
  GeometryConfig geometry; ///< recommended geometry (lengths that reproduce the counts)
  FibreConfig fibres;      ///< layout, angle and requested diamond side of the table
  int paper_matrix = 0;    ///< N_v of the matrix in the table
  int paper_fibre = 0;     ///< N_v of the fibres in the table
};

/// Tables 1 (tube, α = 50/40/30°), 2 (sheet, α = 30/40°) and 3 (four-fibre tube).
std::vector<PaperMesh> paper_meshes();

/// Generates every paper mesh (at `refinement`) and returns one line per mesh: our matrix and
/// fibre counts beside the table's, the resolved lengths, and WallMesh::summary().
std::string paper_mesh_report(int refinement = 0);

} // namespace mesowall::dpd::mesh
