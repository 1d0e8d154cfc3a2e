#pragma once
// Quasi-static loading: the loads (cavity pressures, active tension) grow
// linearly with a load factor s from 0 to 1; Newton solves each increment
// from the previous state. An increment that fails is halved, down to a
// floor, after which the run stops with a ComputationError.
#include "mechanics/newton_solver.h"
#include <functional>

namespace heart
{
struct Loads
{
  double lv_pressure = 0, rv_pressure = 0, active_tension = 0; ///< Pa
  /// Active tension per segment 1-18 (Pa); replaces active_tension if given.
  std::vector<double> segment_tension = {};

  /// Every load times s.
  Loads scaled(double s) const;
  /// The largest active tension of any segment (Pa).
  double peak_tension() const;
};

struct ConvergedStep
{
  double load_factor; ///< s in (0, 1]
  Loads loads;
  int newton_iterations;
};

/// Applies `loads` scaled by s to the problem.
void apply_loads(MechanicsProblem& problem, const Loads& loads, double s);

/// Ramps from s = 0 to 1 in `steps` equal increments (more where one is halved),
/// calling `on_step` after each converged one.
void ramp_loads(MechanicsProblem& problem, NewtonSolver& newton, const Loads& loads, int steps,
                double min_step_fraction, const std::function<void(const ConvergedStep&)>& on_step);
} // namespace heart
