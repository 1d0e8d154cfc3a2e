#include "geometry/fibre_angles.h"
#include "io/units.h"
#include "geometry/aha_segments.h"

#include <dolfinx/common/IndexMap.h>
#include <cmath>
#include <dolfinx/mesh/utils.h>
#include <numeric>

namespace heart
{
double elevation_deg(const std::array<double, 3>& f,
                     const std::array<double, 3>& x,
                     const std::array<double, 3>& axis)
{
  const double rx = x[0] - axis[0], ry = x[1] - axis[1];
  const double r = std::hypot(rx, ry);
  const double circ = (-ry * f[0] + rx * f[1]) / r;
  double e = std::atan2(f[2], circ) * 180 / M_PI;
  // A fibre is a line: f and -f have the same elevation.
  if (e > 90)
    e -= 180;
  else if (e <= -90)
    e += 180;
  return e;
}

LayerElevation mean_elevation_by_layer(const HeartModel& model,
                                       const GenericAnatomy& anatomy)
{
  const auto& mesh = *model.mesh;
  const std::int32_t owned = mesh.topology().index_map(3)->size_local();
  std::vector<std::int32_t> cells(owned);
  std::iota(cells.begin(), cells.end(), 0);
  const std::vector<double> centroid = dolfinx::mesh::compute_midpoints(mesh, 3, cells);
  const auto f0 = model.f0->x()->array();
  const auto& dofmap = *model.f0->function_space()->dofmap();
  // Tags cover every local cell in order (see build_heart_model).
  const auto segment = model.segment->values();
  const auto layer = model.layer->values();
  const auto level = model.level->values();
  const std::array<double, 3> lv_axis = {0, 0, 0};
  const std::array<double, 3> rv_axis
      = anatomy.rv_epi ? std::array<double, 3>{anatomy.rv_epi->centre[0] * units::mm, 0, 0}
                       : lv_axis;
  double sum[4] = {0, 0, 0, 0}, count[4] = {0, 0, 0, 0};
  for (std::int32_t c = 0; c < owned; ++c)
  {
    if (level[c] != basal and level[c] != mid_ventricular)
      continue;
    const int dof = dofmap.cell_dofs(c)[0];
    const std::array<double, 3> f = {f0[3 * dof], f0[3 * dof + 1], f0[3 * dof + 2]};
    const std::array<double, 3> x = {centroid[3 * c], centroid[3 * c + 1],
                                     centroid[3 * c + 2]};
    sum[layer[c]] += elevation_deg(f, x, segment[c] == rv_free_wall_segment ? rv_axis : lv_axis);
    count[layer[c]] += 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, sum, 4, MPI_DOUBLE, MPI_SUM, mesh.comm());
  MPI_Allreduce(MPI_IN_PLACE, count, 4, MPI_DOUBLE, MPI_SUM, mesh.comm());
  return {sum[endo_layer] / count[endo_layer], sum[mid_layer] / count[mid_layer],
          sum[epi_layer] / count[epi_layer]};
}
} // namespace heart
