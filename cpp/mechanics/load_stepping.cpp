#include "mechanics/load_stepping.h"
#include "geometry/material_points.h"
#include "io/units.h"

#include <algorithm>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
Loads Loads::scaled(double s) const
{
  Loads l = {s * lv_pressure, s * rv_pressure, s * active_tension, segment_tension};
  for (double& t : l.segment_tension)
    t *= s;
  return l;
}

double Loads::peak_tension() const
{
  return segment_tension.empty() ? active_tension : std::ranges::max(segment_tension);
}

void apply_loads(MechanicsProblem& problem, const Loads& loads, double s)
{
  problem.set("lv_pressure", s * loads.lv_pressure);
  problem.set("rv_pressure", s * loads.rv_pressure);
  auto t = problem.active_tension->x()->mutable_array();
  if (loads.segment_tension.empty())
  {
    std::ranges::fill(t, s * loads.active_tension);
    return;
  }
  const std::vector<int> segment
      = cell_label_of_points(*problem.model().segment, *problem.active_tension);
  for (std::size_t point = 0; point < t.size(); ++point)
    t[point] = s * loads.segment_tension.at(segment[point] - 1);
}

void ramp_loads(MechanicsProblem& problem, NewtonSolver& newton, const Loads& loads, int steps,
                double min_step_fraction, const std::function<void(const ConvergedStep&)>& on_step)
{
  const double nominal = 1.0 / steps;
  double s = 0, ds = nominal;
  const auto solution = problem.solution->x();
  std::vector<double> start(solution->array().begin(), solution->array().end());
  while (s < 1 - 1e-12)
  {
    ds = std::min(ds, 1 - s);
    apply_loads(problem, loads, s + ds);
    const NewtonReport report = newton.solve();
    if (report.converged)
    {
      s += ds;
      std::copy(solution->array().begin(), solution->array().end(), start.begin());
      on_step({s, loads.scaled(s), report.iterations});
      ds = nominal;
      continue;
    }
    // Back to the last converged state, with half the increment.
    std::copy(start.begin(), start.end(), solution->mutable_array().begin());
    problem.displacement_changed();
    if (ds / 2 < min_step_fraction * nominal)
    {
      const Loads failed = loads.scaled(s + ds);
      throw ComputationError(fmt::format(
          "Newton did not converge at load factor {:.4g} (LV {:.4g} kPa, RV {:.4g} kPa, "
          "active tension {:.4g} kPa at most), even with the increment halved to {:.3g} of a "
          "step: {}; residual {:.3e} N after {} iterations",
          s + ds, failed.lv_pressure / units::kpa, failed.rv_pressure / units::kpa,
          failed.peak_tension() / units::kpa, ds / nominal, report.reason, report.residual,
          report.iterations));
    }
    spdlog::warn("load factor {:.4g}: {}; halving the increment", s + ds, report.reason);
    ds /= 2;
  }
}
} // namespace heart
