#pragma once
// Aspect ratio of tetrahedra, Q = 2 sqrt(6) r_in / l_max (paper section 4.4):
// 1 for the regular tetrahedron, 0 for a degenerate one.
#include <array>
#include <dolfinx/mesh/Mesh.h>

namespace heart
{
using Tetrahedron = std::array<std::array<double, 3>, 4>;

double tetrahedron_quality(const Tetrahedron& t);

struct QualityStatistics
{
  double mean, std, min;
};

/// Statistics of Q over all cells of the (distributed) mesh.
QualityStatistics mesh_quality(const dolfinx::mesh::Mesh& mesh);
} // namespace heart
