#include "imaging/cine_timing.h"

#include "io/errors.h"

#include <cmath>
#include <fmt/format.h>

namespace heart
{
std::vector<double> phase_times_ms(const CineExamination& exam)
{
  std::vector<double> t(exam.phases(), 0.0);
  int slices = 0;
  for (const auto* stack : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& s : *stack)
    {
      for (int p = 0; p < exam.phases(); ++p)
        t[p] += s.trigger_ms[p] - s.trigger_ms[0];
      ++slices;
    }
  for (double& x : t)
    x /= slices;
  return t;
}

CineTiming cine_timing(const CineExamination& exam, double max_dt_ms)
{
  const std::vector<double> t = phase_times_ms(exam);
  CineTiming timing;
  timing.frame_ms = t.back() / double(t.size() - 1);
  if (!(timing.frame_ms > 0 and std::isfinite(timing.frame_ms)))
    throw InputError(fmt::format("the cine's phases are {} ms apart on average: their trigger "
                                 "times do not rise",
                                 timing.frame_ms));
  timing.steps_per_frame = static_cast<int>(std::ceil(timing.frame_ms / max_dt_ms * (1 - 1e-12)));
  timing.dt_ms = timing.frame_ms / timing.steps_per_frame;

  // The mean of the slices' R-R intervals, as the phases' times are means;
  // without one, the phases cover the cycle (retrospective gating). A
  // recorded cycle shorter than the phases' span is not believed.
  double recorded = 0;
  int slices = 0;
  for (const auto* stack : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& s : *stack)
      if (std::isfinite(s.cycle_ms))
        recorded += s.cycle_ms, ++slices;
  const double phases_cycle = timing.frame_ms * double(t.size());
  timing.cycle_ms = slices > 0 ? recorded / slices : phases_cycle;
  if (timing.cycle_ms < t.back() + timing.dt_ms)
    timing.cycle_ms = phases_cycle;
  timing.period_ms = std::round(timing.cycle_ms / timing.dt_ms) * timing.dt_ms;

  timing.off_grid_ms = 0;
  for (double x : t)
  {
    timing.phase_ms.push_back(std::round(x / timing.dt_ms) * timing.dt_ms);
    timing.off_grid_ms = std::max(timing.off_grid_ms, std::abs(x - timing.phase_ms.back()));
  }
  return timing;
}
} // namespace heart
