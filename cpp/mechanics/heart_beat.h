#pragma once
// The electromechanics of a heart beat (paper section 5): the dynamic
// mechanics of forms/mechanics.py (backward Euler), the BCS active law driven
// by a plane wave, and for each cavity its circulation.
//
// Coupling: each cavity pressure p_c is an unknown beside u, with the
// discrete volume balance G_c = V_c(u) - V_c^n + dt Q_c(p_c) = 0 (Q the
// outflow of the valves and Windkessel). Newton on (u, p) by a Schur
// complement on the mechanics Jacobian K:
//   K x_0 = R,  K x_c = dR/dp_c,  du = -x_0 - sum_c x_c dp_c,
//   sum_d (dt Q_c' delta_cd - dV_c/du . x_d) dp_d = -G_c + dV_c/du . x_0,
// one factorisation and 1 + (number of cavities) solves per iteration. While
// both valves are closed, Q_c' = 0 and the balance holds the volume: the
// pressure is then the Lagrange multiplier of that constraint, so the
// isovolumetric phases need no special treatment.
#include "activation/plane_wave.h"
#include "circulation/circulation.h"
#include "geometry/cavity_volumes.h"
#include "mechanics/active_law.h"
#include "mechanics/newton_solver.h"

#include <array>
#include <vector>

namespace heart
{
enum class Phase : int
{
  filling = 0,
  isovolumetric_contraction = 1,
  ejection = 2,
  isovolumetric_relaxation = 3
};
const char* phase_name(Phase p);

/// Figures of one cavity at the end of a step. SI.
struct CavityState
{
  double volume = 0, pressure = 0, outflow = 0, arterial_pressure = 0;
  Phase phase = Phase::filling;
};

struct StepReport
{
  double t;
  std::array<CavityState, 2> cavity; ///< LV, RV
  int newton_iterations;
};

class HeartBeat
{
public:
  HeartBeat(const HeartModel& model, const Config& config);

  /// Quasi-static inflation to the atrial pressures: the state before the
  /// first beat. Returns the converged load steps.
  int preload(const Config& config);

  /// Advances by one time step; a ComputationError if Newton fails.
  StepReport advance(double dt);

  const MechanicsProblem& problem() const { return *_problem; }
  const ActiveLaw& active_law() const { return *_law; }
  bool has_cavity(int c) const { return _cavities[c]; }
  double time() const { return _t; }
  const std::array<CavityState, 2>& state() const { return _state; }

private:
  const HeartModel& _model;
  MechanicsParameters _parameters;
  std::unique_ptr<ActiveLaw> _law;
  std::shared_ptr<dolfinx::fem::Function<double>> _u_prev, _v_prev;
  std::unique_ptr<MechanicsProblem> _problem;
  std::vector<Circulation> _circulation;
  PlaneWave _wave;
  std::array<bool, 2> _cavities;
  std::array<CavityState, 2> _state;
  double _t = 0;
  NewtonSettings _newton;
  std::shared_ptr<dolfinx::fem::Form<double>> _pressure_load[2], _volume_derivative[2];
  std::unique_ptr<CavityVolumes> _volumes;
  std::unique_ptr<dolfinx::la::petsc::Matrix> _K;
  std::unique_ptr<dolfinx::la::petsc::KrylovSolver> _ksp;
};
} // namespace heart
