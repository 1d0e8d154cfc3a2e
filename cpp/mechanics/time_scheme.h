#pragma once
// The time discretisation of the beat. Every variable y of the beat with
// rate f (the displacement with its velocity, the velocity with its
// acceleration, the active law's k_c, tau_c and e_c, each cavity's volume
// with minus its outflow, each Windkessel's distal pressure) steps by
//   y_n+1 = y^ + beta_0 h f(y_n+1),   y^ = c_0 y_n + c_1 y_n-1 + beta_1 h f_n:
// backward Euler in form, with the history y^ in place of y_n and the
// effective step beta_0 h in place of h. So the forms and closed forms of a
// backward-Euler step (forms/mechanics.py, the BCS law, the Windkessel)
// serve every scheme, and so does the step's tangent: y^ is linear in the
// state before the step, and the new rates (y_n+1 - y^) / (beta_0 h) are
// linear in the new state.
//
// "backward-euler": c_0 = 1, c_1 = 0, beta_0 = 1, beta_1 = 0 (first order).
// "two-step": the second-order two-step methods whose amplification at
// infinite stiffness is -rho_inf (beta_1 = rho_inf beta_0), from the
// trapezoidal rule (rho_inf = 1: no numerical damping, energy conserved for
// linear elastodynamics) to BDF2 (rho_inf = 0: L-stable). With the step h
// and the previous one omega h, exactness for quadratics fixes
//   c_1 = -(1 - rho) / (omega (2 + (1 + rho) omega)),  c_0 = 1 - c_1,
//   beta_0 = (1 - c_1 omega^2) / 2,
// so that steps may change (halved where Newton fails). The first step, with
// no y_n-1 (omega -> infinity), is the theta-method with theta = 1/(1 + rho).
// A one-parameter family with the role of generalised-alpha's rho_inf, but
// one rule for every variable of the coupled beat, and each load and
// constraint (the cavity pressure, the multiplier of the isovolumetric
// phases) at the end of the step.
#include "io/config.h"

#include <span>
#include <string>
#include <vector>

namespace heart
{
/// The coefficients of one step.
struct StepRule
{
  double c0 = 1, c1 = 0, beta0 = 1, beta1 = 0;
  double h = 0;         ///< the step
  double h_before = 0;  ///< the previous step (0: none)
  /// Second order: the law's frozen rates extrapolated to the step's end.
  bool extrapolates_rates = false;

  /// The step that replaces h in a backward-Euler step: beta_0 h.
  double effective_dt() const { return beta0 * h; }
  /// y^ from y_n, y_n-1 and f_n.
  double history(double y, double y_before, double rate) const
  {
    return c0 * y + c1 * y_before + beta1 * h * rate;
  }
  std::vector<double> history(std::span<const double> y, std::span<const double> y_before,
                              std::span<const double> rate) const;
  /// The rate at the step's end: (y_n+1 - y^) / (beta_0 h).
  double rate(double y_next, double y_history) const { return (y_next - y_history) / effective_dt(); }
  std::vector<double> rate(std::span<const double> y_next, std::span<const double> y_history) const;
  /// A rate at the step's end from y_n-1, y_n and f_n (the quadratic through
  /// them), for a coefficient a step freezes: second order where the scheme
  /// is, f_n otherwise.
  std::vector<double> extrapolated_rate(std::span<const double> y, std::span<const double> y_before,
                                        std::span<const double> rate) const;
};

class TimeScheme
{
public:
  /// time.scheme and time.rho_inf.
  explicit TimeScheme(const Config& config);
  TimeScheme(const std::string& name, double rho_inf);

  /// The rule of a step h after a step h_before (0: the first step).
  StepRule rule(double h, double h_before) const;

  const std::string& name() const { return _name; }
  bool second_order() const { return _name == "two-step"; }
  /// The weight w of the step's end in the deformation gradient of the
  /// viscous strain rate sym(F_w^T grad v), F_w = I + grad(w u + (1 - w) u^):
  /// 1/2 for backward Euler, where it is (E(u) - E(u^)) / dt exactly; 1 (the
  /// rate at the step's end) for the second-order rule.
  double viscous_weight() const { return second_order() ? 1.0 : 0.5; }

private:
  std::string _name;
  double _rho;
};

/// The steps of one beat, time.period_ms / time.dt_ms. An InputError when
/// the beat is not a whole number of steps: the activation and prescribed
/// pressures repeat every period, and the steps would drift from them.
int steps_per_beat(const Config& config);
} // namespace heart
