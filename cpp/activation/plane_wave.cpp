#include "activation/plane_wave.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <numeric>

namespace heart
{
double ActionPotential::operator()(double t) const
{
  if (t < 0)
    return rest_mv;
  return rest_mv + (peak_mv - rest_mv) * (1 - std::exp(-t / upstroke_s))
                       / (1 + std::exp((t - duration_s) / repolarisation_s));
}

PlaneWave PlaneWave::from_config(const Config& c, double apex_z)
{
  PlaneWave w;
  w.potential.duration_s = c.real("activation.ap_duration_ms") * 1e-3;
  w.gain = c.real("activation.h_per_mv_s");
  w.threshold_mv = c.real("activation.threshold_mv");
  w.speed = c.real("activation.speed_m_per_s");
  w.period = c.real("time.period_ms") * 1e-3;
  w.apex_z = apex_z;
  return w;
}

double PlaneWave::input(double z, double t) const
{
  const double in_beat = t - period * std::floor(t / period);
  return gain * (potential(in_beat - (z - apex_z) / speed) - threshold_mv);
}

void PlaneWave::fill(dolfinx::fem::Function<double>& activation, double t) const
{
  const auto& mesh = *activation.function_space()->mesh();
  const auto map = mesh.topology().index_map(3);
  std::vector<std::int32_t> cells(map->size_local() + map->num_ghosts());
  std::iota(cells.begin(), cells.end(), 0);
  const std::vector<double> x = dolfinx::mesh::compute_midpoints(mesh, 3, cells);
  auto values = activation.x()->mutable_array();
  const auto& dofmap = *activation.function_space()->dofmap();
  for (std::int32_t c : cells)
    values[dofmap.cell_dofs(c)[0]] = input(x[3 * c + 2], t);
}
} // namespace heart
