#pragma once
// Tetrahedral meshing of the generic anatomy with gmsh (OpenCASCADE booleans
// of ellipsoids, Delaunay volume mesher). Serial: called on one rank.
#include "geometry/generic_anatomy.h"
#include <cstdint>
#include <vector>

namespace heart
{
/// A mesh as plain arrays, nodes numbered from 0.
struct TetrahedralMesh
{
  std::vector<double> x;               ///< (nodes, 3), mm
  std::vector<std::int64_t> cells;     ///< (cells, 4)
  std::vector<std::int32_t> region;    ///< per cell: tags::lv_wall / rv_wall
  std::vector<std::int64_t> facets;    ///< (boundary facets, 3)
  std::vector<std::int32_t> facet_tag; ///< per facet: tags::lv_endocardium ...
};

/// Meshes the anatomy with target edge length `size` (mm).
TetrahedralMesh mesh_anatomy(const GenericAnatomy& anatomy, double size);
} // namespace heart
