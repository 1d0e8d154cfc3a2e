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
  const auto& axis = model.base_normal;
  std::array<double, 3> best = {0, 0, 0};
  double best_height = std::numeric_limits<double>::max();
  for (std::int32_t n : nodes)
  {
    const double height = x[3 * n] * axis[0] + x[3 * n + 1] * axis[1] + x[3 * n + 2] * axis[2];
    if (height < best_height)
    {
      best = {x[3 * n], x[3 * n + 1], x[3 * n + 2]};
      best_height = height;
    }
  }
  int rank;
  MPI_Comm_rank(mesh.comm(), &rank);
  struct
  {
    double height;
    int rank;
  } mine = {best_height, rank}, lowest;
  MPI_Allreduce(&mine, &lowest, 1, MPI_DOUBLE_INT, MPI_MINLOC, mesh.comm());
  MPI_Bcast(best.data(), 3, MPI_DOUBLE, lowest.rank, mesh.comm());
  return best;
}

std::int32_t owned_dof_at(const dolfinx::fem::FunctionSpace& V, const std::array<double, 3>& point)
{
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  const std::int32_t owned = V.dofmap()->index_map->size_local();
  std::int32_t found = -1;
  for (std::int32_t i = 0; i < owned; ++i)
  {
    const double d2 = std::pow(x[3 * i] - point[0], 2) + std::pow(x[3 * i + 1] - point[1], 2)
                      + std::pow(x[3 * i + 2] - point[2], 2);
    if (d2 < 1e-20)
      found = i;
  }
  int count = found >= 0, total;
  MPI_Allreduce(&count, &total, 1, MPI_INT, MPI_SUM, V.mesh()->comm());
  if (total != 1)
    throw std::logic_error("owned_dof_at: the point is not a dof point");
  return found;
}

std::array<double, 3> value_at_node(const dolfinx::fem::Function<double>& u,
                                    const std::array<double, 3>& point)
{
  const auto& V = *u.function_space();
  const std::int32_t i = owned_dof_at(V, point);
  const int bs = V.dofmap()->index_map_bs();
  const auto values = u.x()->array();
  std::array<double, 3> value = {0, 0, 0};
  if (i >= 0)
    value = {values[bs * i], values[bs * i + 1], values[bs * i + 2]};
  MPI_Allreduce(MPI_IN_PLACE, value.data(), 3, MPI_DOUBLE, MPI_SUM, V.mesh()->comm());
  return value;
}
} // namespace heart
