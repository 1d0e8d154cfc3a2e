#include "assimilation/point_observation.h"
#include "io/units.h"
#include "io/errors.h"

#include <dolfinx/fem/Function.h>
#include <dolfinx/geometry/BoundingBoxTree.h>
#include <dolfinx/geometry/utils.h>
#include <fmt/format.h>

namespace heart
{
using namespace dolfinx;

PointObservation::PointObservation(const HeartModel& model,
                                   std::shared_ptr<const fem::FunctionSpace> V,
                                   const std::vector<std::array<double, 3>>& points)
    : _comm(model.mesh->comm()), _points(points.size())
{
  const mesh::Mesh& mesh = *model.mesh;
  const int tdim = mesh.topology().dim();
  const geometry::BoundingBoxTree tree(mesh, tdim);
  std::vector<double> x;
  for (const auto& p : points)
    x.insert(x.end(), p.begin(), p.end());
  const auto candidates = geometry::compute_collisions(tree, x);
  const auto cells = geometry::compute_colliding_cells(mesh, candidates, x);

  // Each point is evaluated by the lowest rank with a cell that holds it.
  int rank, size;
  MPI_Comm_rank(_comm, &rank);
  MPI_Comm_size(_comm, &size);
  std::vector<int> owner(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    owner[i] = cells.links(i).empty() ? size : rank;
  MPI_Allreduce(MPI_IN_PLACE, owner.data(), int(owner.size()), MPI_INT, MPI_MIN, _comm);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (owner[i] == size)
      throw InputError(fmt::format("the observed point ({:.6g}, {:.6g}, {:.6g}) mm is outside "
                                   "the heart's reference configuration",
                                   points[i][0] / units::mm, points[i][1] / units::mm,
                                   points[i][2] / units::mm));

  // Basis values by evaluating a field that is 1 at one dof at a time.
  fem::Function<double> unit(std::const_pointer_cast<fem::FunctionSpace>(V));
  auto values = unit.x()->mutable_array();
  const int bs = V->dofmap()->bs();
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (owner[i] != rank)
      continue;
    const std::int32_t cell = cells.links(i)[0];
    Stencil s{i, {}, {}};
    for (std::int32_t dof : V->dofmap()->cell_dofs(cell))
    {
      values[bs * dof] = 1;
      std::array<double, 3> u;
      unit.eval(std::span(x.data() + 3 * i, 3), {1, 3}, std::span(&cell, 1), std::span(u), {1, 3});
      values[bs * dof] = 0;
      s.dofs.push_back(dof);
      s.weights.push_back(u[0]);
    }
    _stencils.push_back(std::move(s));
  }
}

std::vector<double> PointObservation::operator()(const std::vector<double>& u) const
{
  std::vector<double> values(3 * _points, 0.0);
  for (const Stencil& s : _stencils)
    for (std::size_t k = 0; k < s.dofs.size(); ++k)
      for (int c = 0; c < 3; ++c)
        values[3 * s.point + c] += s.weights[k] * u[3 * s.dofs[k] + c];
  MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_SUM, _comm);
  return values;
}
} // namespace heart
