#pragma once
// The circulation seen by one ventricle (paper section 5.3): a prescribed
// atrial pressure, two valves, and a three-element Windkessel artery.
//
// Windkessel (eqs. 4-5): C dP_ar/dt + (P_ar - P_sv)/R_p = (1 + R_c/R_p) Q
// + R_c C dQ/dt while the ventricle ejects (Q > 0), the same with Q = 0
// otherwise. This is R_c in series with C parallel to R_p: with the distal
// pressure P_d, C dP_d/dt + (P_d - P_sv)/R_p = Q and P_ar = P_d + R_c Q. The
// state is P_d (held by the caller); over a step with constant Q,
//   P_d(t + dt) = P_sv + R_p Q + (P_d(t) - P_sv - R_p Q) d(dt / (R_p C)),
// with the exact decay d(x) = exp(-x), or d(x) = 1 / (1 + x), the backward-
// Euler step that a second-order rule of time_scheme.h needs (there P_d(t)
// is the rule's history and dt its effective step: exp would leave an error
// of first order).
//
// Valves, regularised double contact (eq. 3, fig. 7b): the outflow is
//   Q = K (P_v - P_ar)   if P_v > P_ar   (aortic/pulmonary valve open),
//   Q = K (P_v - P_at)   if P_v < P_at   (mitral/tricuspid valve open),
//   Q = 0                otherwise        (both closed),
// with a large valve conductance K in place of the vertical contact branches.
// SI units: Pa, m^3/s, Pa s/m^3, m^3/Pa.

#include <utility>

namespace heart
{
struct CirculationParameters
{
  double R_p, R_c, C, P_sv; ///< Windkessel
  double P_at;              ///< atrial pressure
  double K;                 ///< valve conductance when open
};

/// Outflow of the ventricle over a step and its derivatives in P_v and in
/// the distal pressure P_d at the start of the step.
struct Outflow
{
  double Q, dQ_dP, dQ_dPd;
};

/// The derivatives of a pressure at the end of a step in the step's outflow
/// Q and in the distal pressure P_d at its start (for the tangent of a beat).
struct PressurePartials
{
  double dQ, dPd;
};

class Circulation
{
public:
  Circulation(const CirculationParameters& p, bool exact_decay) : _p(p), _exact_decay(exact_decay) {}

  /// Outflow over a step of length dt from the distal pressure P_d if the
  /// ventricular pressure is P_v at its end, the Windkessel reacting to that
  /// flow (implicit in Q).
  Outflow outflow(double P_v, double P_d, double dt) const;

  /// Arterial pressure at the end of a step of outflow Q from P_d.
  double arterial_pressure(double Q, double P_d, double dt) const;

  /// Distal pressure at the end of a step of outflow Q from P_d.
  double distal_pressure(double Q, double P_d, double dt) const;

  PressurePartials arterial_pressure_partials(double Q, double dt) const;
  PressurePartials distal_pressure_partials(double Q, double dt) const;

  /// dP_d/dt for the outflow Q and the distal pressure P_d (eq. 5).
  double distal_rate(double Q, double P_d) const;

private:
  /// P_ar(Q) = a + b Q at the end of a step of length dt from P_d.
  std::pair<double, double> arterial_line(double P_d, double dt) const;
  /// d(dt / (R_p C)).
  double decay(double dt) const;

  CirculationParameters _p;
  bool _exact_decay;
};
} // namespace heart
