#include "geometry/mesh_quality.h"
#include "geometry/vec3.h"
#include <dolfinx/common/IndexMap.h>
#include <cmath>

namespace heart
{
double tetrahedron_quality(const Tetrahedron& t)
{
  // r_in = 3 V / (total face area)
  const double volume = std::abs(signed_volume(t));
  double area = 0, l_max = 0;
  constexpr int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& f : faces)
    area += 0.5 * norm(cross(t[f[1]] - t[f[0]], t[f[2]] - t[f[0]]));
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      l_max = std::max(l_max, norm(t[i] - t[j]));
  return 2 * std::sqrt(6.0) * (3 * volume / area) / l_max;
}

namespace
{
Tetrahedron cell_tetrahedron(const dolfinx::mesh::Mesh& mesh, std::int32_t c)
{
  const auto x = mesh.geometry().x();
  const auto nodes = mesh.geometry().dofmap().links(c);
  Tetrahedron t;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      t[i][j] = x[3 * nodes[i] + j];
  return t;
}

std::int32_t owned_cells(const dolfinx::mesh::Mesh& mesh)
{
  return mesh.topology().index_map(3)->size_local();
}
} // namespace

QualityStatistics mesh_quality(const dolfinx::mesh::Mesh& mesh)
{
  const std::int32_t owned = owned_cells(mesh);
  double sum = 0, sum2 = 0, min = 1;
  for (std::int32_t c = 0; c < owned; ++c)
  {
    const double q = tetrahedron_quality(cell_tetrahedron(mesh, c));
    sum += q;
    sum2 += q * q;
    min = std::min(min, q);
  }
  double local[3] = {sum, sum2, double(owned)}, total[3];
  MPI_Allreduce(local, total, 3, MPI_DOUBLE, MPI_SUM, mesh.comm());
  MPI_Allreduce(MPI_IN_PLACE, &min, 1, MPI_DOUBLE, MPI_MIN, mesh.comm());
  const double mean = total[0] / total[2];
  return {mean, std::sqrt(std::max(0.0, total[1] / total[2] - mean * mean)), min};
}

std::vector<double> signed_cell_volumes(const dolfinx::mesh::Mesh& mesh)
{
  std::vector<double> v(owned_cells(mesh));
  for (std::int32_t c = 0; c < std::int32_t(v.size()); ++c)
    v[c] = signed_volume(cell_tetrahedron(mesh, c));
  return v;
}

std::int64_t inverted_cells(const dolfinx::mesh::Mesh& mesh, const std::vector<double>& before)
{
  const std::vector<double> now = signed_cell_volumes(mesh);
  std::int64_t inverted = 0;
  for (std::size_t c = 0; c < now.size(); ++c)
    inverted += (now[c] > 0) != (before.at(c) > 0);
  MPI_Allreduce(MPI_IN_PLACE, &inverted, 1, MPI_INT64_T, MPI_SUM, mesh.comm());
  return inverted;
}
} // namespace heart
