#pragma once
// Electrical input u(x, t) of the active law (paper section 5.1), per cell,
// from one of the sources of [activation] kind:
//   plane_wave   u = h [U(t - t_a(x)) - U_lim], t_a = (x - x_apex).n_b / v: a
//                plane wave from apex to base along the long axis (the base
//                normal n_b), U a transmembrane potential;
//   times_file   the same with the activation times t_a read from a file;
//   input_file   one u(t) for the whole heart (verification).
// t is the time within the beat: the pattern repeats every beat.
#include "geometry/heart_model.h"
#include "io/config.h"
#include "io/time_series.h"

#include <optional>

namespace heart
{
/// Transmembrane potential (mV) a time t (s) after depolarisation: rest,
/// a fast upstroke, a plateau and repolarisation (paper fig. 5),
///   U = U_rest + (U_peak - U_rest) (1 - exp(-t/t_up)) / (1 + exp((t - APD)/t_down)).
struct ActionPotential
{
  double rest_mv = -90, peak_mv = 20;
  double upstroke_s = 0.002, duration_s = 0.3, repolarisation_s = 0.015;

  double operator()(double t) const;
};

class Activation
{
public:
  /// An InputError if a file is missing or malformed.
  Activation(const Config& config, const HeartModel& model);

  /// Sets u (1/s) at time t (s): per cell, at every point of `activation`'s
  /// space in the cell.
  void fill(dolfinx::fem::Function<double>& activation, double t) const;

private:
  ActionPotential _potential;
  double _gain, _threshold_mv, _period;
  std::vector<double> _times; ///< t_a (s) per cell, local and ghost
  std::optional<TimeSeries> _uniform_input;
};
} // namespace heart
