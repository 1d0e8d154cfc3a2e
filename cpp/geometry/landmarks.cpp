#include "geometry/landmarks.h"

#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <limits>

namespace heart
{
std::array<double, 3> lowest_point(const HeartModel& model, int tag)
{
  const auto& mesh = *model.mesh;
  const std::vector<std::int32_t> facets = model.boundary->find(tag);
  const auto nodes = dolfinx::mesh::entities_to_geometry(mesh, 2, facets, false);
  const auto x = mesh.geometry().x();
  std::array<double, 3> best = {0, 0, std::numeric_limits<double>::max()};
  for (std::int32_t n : nodes)
    if (x[3 * n + 2] < best[2])
      best = {x[3 * n], x[3 * n + 1], x[3 * n + 2]};
  int rank;
  MPI_Comm_rank(mesh.comm(), &rank);
  struct
  {
    double z;
    int rank;
  } mine = {best[2], rank}, lowest;
  MPI_Allreduce(&mine, &lowest, 1, MPI_DOUBLE_INT, MPI_MINLOC, mesh.comm());
  MPI_Bcast(best.data(), 3, MPI_DOUBLE, lowest.rank, mesh.comm());
  return best;
}

std::array<double, 3> value_at_node(const dolfinx::fem::Function<double>& u,
                                    const std::array<double, 3>& point)
{
  const auto& V = *u.function_space();
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  const std::int32_t owned = V.dofmap()->index_map->size_local();
  const int bs = V.dofmap()->index_map_bs();
  const auto values = u.x()->array();
  double sum[4] = {0, 0, 0, 0};
  for (std::int32_t i = 0; i < owned; ++i)
  {
    const double d2 = std::pow(x[3 * i] - point[0], 2) + std::pow(x[3 * i + 1] - point[1], 2)
                      + std::pow(x[3 * i + 2] - point[2], 2);
    if (d2 < 1e-20)
    {
      for (int k = 0; k < 3; ++k)
        sum[k] += values[bs * i + k];
      sum[3] += 1;
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sum, 4, MPI_DOUBLE, MPI_SUM, V.mesh()->comm());
  if (sum[3] != 1)
    throw std::logic_error("value_at_node: the point is not a dof point");
  return {sum[0], sum[1], sum[2]};
}
} // namespace heart
