#pragma once
/// @file wall.h
/// @brief Geometry-kind dispatch: make_wall() builds a tube or a sheet from GeometryConfig::kind;
/// resolved_geometry() returns the geometry with the sizes the generator actually produces.

#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

namespace mesowall::dpd::mesh {

/// make_tube or make_sheet according to g.kind.
WallMesh make_wall(const GeometryConfig& g, const FibreConfig& f);

/// The geometry as generated: tube length rounded to whole ring spacings, sheet width/length to
/// whole edge lengths / (an even number of) row spacings (docs/meshes.md). Use it for the
/// continuum references so that both sides see the same sizes.
GeometryConfig resolved_geometry(const GeometryConfig& g);

} // namespace mesowall::dpd::mesh
