#pragma once
// Aspect ratio of tetrahedra, Q = 2 sqrt(6) r_in / l_max (paper section 4.4):
// 1 for the regular tetrahedron, 0 for a degenerate one.
#include "geometry/tetrahedron.h"
#include <cstdint>
#include <dolfinx/mesh/Mesh.h>
#include <vector>

namespace heart
{
double tetrahedron_quality(const Tetrahedron& t);

struct QualityStatistics
{
  double mean, std, min;
};

/// Statistics of Q over all cells of the (distributed) mesh.
QualityStatistics mesh_quality(const dolfinx::mesh::Mesh& mesh);

/// The signed volume of each cell this process owns, at the mesh's nodes.
std::vector<double> signed_cell_volumes(const dolfinx::mesh::Mesh& mesh);

/// How many cells of the (distributed) mesh have turned inside out since
/// `before`, the mesh's signed_cell_volumes then. Collective.
std::int64_t inverted_cells(const dolfinx::mesh::Mesh& mesh, const std::vector<double>& before);
} // namespace heart
