#include "circulation/circulation.h"
#include <algorithm>
#include <cmath>

namespace heart
{
double Circulation::decay(double dt) const
{
  const double x = dt / (_p.R_p * _p.C);
  return _exact_decay ? std::exp(-x) : 1 / (1 + x);
}

double Circulation::distal_rate(double Q, double P_d) const
{
  return (std::max(Q, 0.0) - (P_d - _p.P_sv) / _p.R_p) / _p.C;
}

std::pair<double, double> Circulation::arterial_line(double P_d, double dt) const
{
  const double e = decay(dt);
  // P_d(t + dt) = P_sv + (P_d - P_sv) e + R_p (1 - e) Q, and P_ar = P_d + R_c Q.
  return {_p.P_sv + (P_d - _p.P_sv) * e, _p.R_p * (1 - e) + _p.R_c};
}

double Circulation::arterial_pressure(double Q, double P_d, double dt) const
{
  const auto [a, b] = arterial_line(P_d, dt);
  return Q > 0 ? a + b * Q : a;
}

Outflow Circulation::outflow(double P_v, double P_d, double dt) const
{
  const auto [a, b] = arterial_line(P_d, dt);
  if (P_v > a) // ejection: Q = K (P_v - a - b Q)
  {
    const double g = _p.K / (1 + _p.K * b);
    return {g * (P_v - a), g, -g * decay(dt)};
  }
  if (P_v < _p.P_at) // filling
    return {_p.K * (P_v - _p.P_at), _p.K, 0};
  return {0, 0, 0};
}

PressurePartials Circulation::arterial_pressure_partials(double Q, double dt) const
{
  const double e = decay(dt);
  return {Q > 0 ? _p.R_p * (1 - e) + _p.R_c : 0, e};
}

PressurePartials Circulation::distal_pressure_partials(double Q, double dt) const
{
  const double e = decay(dt);
  return {Q > 0 ? _p.R_p * (1 - e) : 0, e};
}

double Circulation::distal_pressure(double Q, double P_d, double dt) const
{
  const double q = std::max(Q, 0.0); // no arterial flow back into the ventricle
  const double e = decay(dt);
  return _p.P_sv + _p.R_p * q + (P_d - _p.P_sv - _p.R_p * q) * e;
}
} // namespace heart
