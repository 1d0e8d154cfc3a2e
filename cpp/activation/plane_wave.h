#pragma once
// Electrical input of the active law (paper section 5.1): a plane wave from
// apex to base, u(x, t) = h [U(t - x/v) - U_lim], with x the distance from
// the apex along the long axis and U a transmembrane potential over one beat.
#include "geometry/heart_model.h"
#include "io/config.h"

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

struct PlaneWave
{
  ActionPotential potential;
  double gain = 0.25;           ///< h, 1/(mV s)
  double threshold_mv = -30;    ///< U_lim
  double speed = 3;             ///< v, m/s
  double period = 0.8;          ///< beat length, s
  double apex_z = 0;            ///< where the wave starts, m

  static PlaneWave from_config(const Config& config, double apex_z);

  /// u (1/s) at height z (m) and time t (s).
  double input(double z, double t) const;

  /// Sets u per cell from the cell centroids.
  void fill(dolfinx::fem::Function<double>& activation, double t) const;
};
} // namespace heart
