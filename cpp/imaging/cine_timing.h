#pragma once
// The cardiac cycle of a cine examination as the beat's time grid: a beat
// that starts at the first phase (end-diastole, at the R wave) and reaches
// every later phase at one of its time steps, so that the motion tracked in
// the images is compared with the beat's at the same times.
#include "imaging/cine_examination.h"

namespace heart
{
/// The time of each phase from the first (ms): the mean over the slices of
/// their TriggerTimes (each slice was acquired over its own heart beats, of
/// its own R-R interval, so that its phases are its own).
std::vector<double> phase_times_ms(const CineExamination& exam);

struct CineTiming
{
  double frame_ms;     ///< between phases (their mean)
  int steps_per_frame; ///< time steps of the beat between phases
  double dt_ms;        ///< frame_ms / steps_per_frame
  double cycle_ms;     ///< the R-R interval: the slices' NominalInterval, or the phases'
  double period_ms;    ///< the cycle in whole time steps
  /// Each phase's time on the grid: the time step nearest its mean
  /// TriggerTime (phase_times_ms), which is off by up to `off_grid_ms`.
  std::vector<double> phase_ms;
  double off_grid_ms;
};

/// The beat's time grid for `exam`, with time steps of at most `max_dt_ms`.
CineTiming cine_timing(const CineExamination& exam, double max_dt_ms);
} // namespace heart
