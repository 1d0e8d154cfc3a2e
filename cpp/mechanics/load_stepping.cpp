#include "mechanics/load_stepping.h"
#include "io/units.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
void apply_loads(MechanicsProblem& problem, const Loads& loads, double s)
{
  problem.set("lv_pressure", s * loads.lv_pressure);
  problem.set("rv_pressure", s * loads.rv_pressure);
  auto t = problem.active_tension->x()->mutable_array();
  const auto& dofmap = *problem.active_tension->function_space()->dofmap();
  const auto segment = problem.model().segment->values(); // every local cell, in order
  for (std::size_t c = 0; c < segment.size(); ++c)
    for (std::int32_t point : dofmap.cell_dofs(c))
      t[point] = s * (loads.segment_tension.empty() ? loads.active_tension
                                                    : loads.segment_tension.at(segment[c] - 1));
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
      on_step({s, {s * loads.lv_pressure, s * loads.rv_pressure, s * loads.active_tension},
               report.iterations});
      ds = nominal;
      continue;
    }
    // Back to the last converged state, with half the increment.
    std::copy(start.begin(), start.end(), solution->mutable_array().begin());
    problem.displacement_changed();
    if (ds / 2 < min_step_fraction * nominal)
      throw ComputationError(fmt::format(
          "Newton did not converge at load factor {:.4g} (LV {:.4g} kPa, RV {:.4g} kPa, "
          "active tension {:.4g} kPa), even with the increment halved to {:.3g} of a "
          "step: {}; residual {:.3e} N after {} iterations",
          s + ds, (s + ds) * loads.lv_pressure / units::kpa, (s + ds) * loads.rv_pressure / units::kpa,
          (s + ds) * loads.active_tension / units::kpa, ds / nominal, report.reason,
          report.residual, report.iterations));
    spdlog::warn("load factor {:.4g}: {}; halving the increment", s + ds, report.reason);
    ds /= 2;
  }
}
} // namespace heart
