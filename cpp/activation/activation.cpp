#include "activation/activation.h"
#include "io/units.h"
#include "geometry/boundary_tags.h"
#include "geometry/landmarks.h"
#include "io/csv_table.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <fmt/format.h>
#include <limits>
#include <numeric>

namespace heart
{
namespace
{
/// Centroids of the local and ghost cells, in the cells' order (m).
std::vector<double> cell_centroids(const dolfinx::mesh::Mesh& mesh)
{
  const auto map = mesh.topology().index_map(3);
  std::vector<std::int32_t> cells(map->size_local() + map->num_ghosts());
  std::iota(cells.begin(), cells.end(), 0);
  return dolfinx::mesh::compute_midpoints(mesh, 3, cells);
}

/// Per cell, the time of the nearest point of the table (brute force: the
/// tables are a few thousand points).
std::vector<double> nearest_point_times(const std::vector<double>& x, const CsvTable& table)
{
  const auto &px = table.column("x_mm"), &py = table.column("y_mm"), &pz = table.column("z_mm"),
             &pt = table.column("t_ms");
  std::vector<double> times(x.size() / 3);
  for (std::size_t c = 0; c < times.size(); ++c)
  {
    double best = std::numeric_limits<double>::max();
    for (std::size_t k = 0; k < table.rows(); ++k)
    {
      const double dx = x[3 * c] / units::mm - px[k], dy = x[3 * c + 1] / units::mm - py[k],
                   dz = x[3 * c + 2] / units::mm - pz[k];
      const double d = dx * dx + dy * dy + dz * dz;
      if (d < best)
      {
        best = d;
        times[c] = pt[k] * units::ms;
      }
    }
  }
  return times;
}
} // namespace

double ActionPotential::operator()(double t) const
{
  if (t < 0)
    return rest_mv;
  return rest_mv + (peak_mv - rest_mv) * (1 - std::exp(-t / upstroke_s))
                       / (1 + std::exp((t - duration_s) / repolarisation_s));
}

Activation::Activation(const Config& c, const HeartModel& model)
    : _gain(c.real("activation.h_per_mv_s")), _threshold_mv(c.real("activation.threshold_mv")),
      _period(c.real("time.period_ms") * units::ms)
{
  _potential.duration_s = c.real("activation.ap_duration_ms") * units::ms;
  const std::string& kind = c.string("activation.kind");
  const std::vector<double> x = cell_centroids(*model.mesh);
  if (kind == "plane_wave")
  {
    // t_a = the distance from the apex along the long axis over the speed.
    const std::array<double, 3> apex = lowest_point(model, tags::epicardium);
    const auto& axis = model.base_normal;
    const double speed = c.real("activation.speed_m_per_s");
    for (std::size_t k = 0; k < x.size(); k += 3)
      _times.push_back(((x[k] - apex[0]) * axis[0] + (x[k + 1] - apex[1]) * axis[1]
                        + (x[k + 2] - apex[2]) * axis[2])
                       / speed);
  }
  else if (kind == "times_file")
  {
    const std::string key = "activation.times_file";
    _times = nearest_point_times(
        x, CsvTable::read(c.string(key), {"x_mm", "y_mm", "z_mm", "t_ms"}, key));
  }
  else
  {
    const std::string key = "activation.input_file";
    const CsvTable table = CsvTable::read(c.string(key), {"t_s", "u_per_s"}, key);
    _uniform_input.emplace(table.column("t_s"), table.column("u_per_s"), _period, key);
  }
}

void Activation::fill(dolfinx::fem::Function<double>& activation, double t) const
{
  auto values = activation.x()->mutable_array();
  const auto& dofmap = *activation.function_space()->dofmap();
  if (_uniform_input)
  {
    std::fill(values.begin(), values.end(), (*_uniform_input)(t));
    return;
  }
  const double in_beat = time_in_beat(t, _period);
  for (std::size_t c = 0; c < _times.size(); ++c)
    for (std::int32_t point : dofmap.cell_dofs(c))
      values[point] = _gain * (_potential(in_beat - _times[c]) - _threshold_mv);
}
} // namespace heart
