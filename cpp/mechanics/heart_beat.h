#pragma once
// The electromechanics of a heart beat (paper section 5): the dynamic
// mechanics of forms/mechanics.py (in any formulation), the BCS active law
// driven by the electrical input, and for each cavity its circulation, all
// stepped by one rule of time_scheme.h (backward Euler, or second order).
//
// The state of a step is one BeatState; HeartBeat::advance maps it to the
// state one step later and changes nothing else that the future depends on.
//
// Coupling: each cavity pressure p_c is an unknown beside u (the mechanics'
// unknowns: the displacement, and with a mixed formulation the pressure
// field), with the discrete volume balance G_c = V_c(u) - V_c^n + dt Q_c(p_c)
// = 0 (Q the outflow of the valves and Windkessel; with a two-step rule V_c^n
// is the volume's history and dt the effective step). Newton on (u, p) by a
// Schur complement on the mechanics Jacobian K:
//   K x_0 = R,  K x_c = dR/dp_c,  du = -x_0 - sum_c x_c dp_c,
//   sum_d (dt Q_c' delta_cd - dV_c/du . x_d) dp_d = -G_c + dV_c/du . x_0,
// one factorisation and 1 + (number of cavities) solves per iteration. While
// both valves are closed, Q_c' = 0 and the balance holds the volume: the
// pressure is then the Lagrange multiplier of that constraint, so the
// isovolumetric phases need no special treatment. With prescribed pressures
// (circulation.mode = "prescribed") the row of a cavity is p_c = P_c(t).
//
// Newton is modified: K, its factorisation and the x_c are kept from one
// iteration and one step to the next, and rebuilt when an iteration reduces
// the residual by less than a factor 2 or the time step changes. The residual
// and the balance are always exact, so the converged step is the same.
// With solver.linear = "gamg" the "factorisation" is GMRES's preconditioner
// (newton_solver.h), made from the kept K, and every solve is GMRES with K.
#include "activation/activation.h"
#include "circulation/circulation.h"
#include "geometry/cavity_volumes.h"
#include "io/time_series.h"
#include "mechanics/active_law.h"
#include "mechanics/newton_solver.h"
#include "mechanics/step_linearisation.h"
#include "mechanics/time_scheme.h"

#include <array>
#include <functional>
#include <optional>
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

/// The solution of the 2 x 2 system S x = b.
std::array<double, 2> solve_2x2(const std::array<std::array<double, 2>, 2>& S,
                                const std::array<double, 2>& b);

/// One cavity at the end of a step. SI.
struct CavityState
{
  double volume = 0, pressure = 0;
  double outflow = 0;           ///< Q over the step, positive when ejecting
  double arterial_pressure = 0; ///< P_ar (NaN with prescribed pressures)
  double distal_pressure = 0;   ///< the Windkessel's state P_d
  double distal_rate = 0;       ///< dP_d/dt at the step's end (the rule's)
  Phase phase = Phase::filling;
};

/// The variables of a state one step earlier: what a two-step rule reads
/// besides the state and its rates.
struct PreviousStep
{
  std::vector<double> u, v, kc, tauc, ec;
  std::array<double, 2> volume{}, distal_pressure{};
  double dt = 0; ///< the step from there to the state; 0: the state has no past
};

/// Everything the rest of the beat depends on, at time t. The derivative of
/// a state in a parameter (its tangent) has the same shape but for the
/// active stress, which it leaves empty: every other field differentiated,
/// t, phases and iterations unused.
struct BeatState
{
  double t = 0;
  /// Displacement (m) and velocity (m/s): dofs of the displacement space,
  /// ghosts included.
  std::vector<double> u, v;
  /// Acceleration (m/s^2), the velocity's rate, on the same dofs.
  std::vector<double> a;
  /// A mixed formulation's pressure field (Pa, dofs of its space, ghosts
  /// included; empty without one). The next step's residual does not read
  /// it: Newton starts from it.
  std::vector<double> p;
  ActiveState active;
  std::array<CavityState, 2> cavity; ///< LV, RV
  PreviousStep previous;
  /// Newton iterations of the step that reached this state (a report).
  int newton_iterations = 0;
};

/// The tangent of a state that does not depend on the parameters: zeros of
/// the same shape.
BeatState zero_tangent(const BeatState& state);

/// The variables of `s` as the previous step of a state dt later.
PreviousStep previous_step(const BeatState& s, double dt);

/// What a step from a state reads under its rule: the histories y^ of
/// time_scheme.h of the displacement, the velocity, the law's k_c, tau_c and
/// e_c (with the rate of e_c that the step freezes), the cavity volumes and
/// the distal pressures. Linear in the state, so it maps a tangent too.
struct StepInputs
{
  std::vector<double> u, v;
  ActiveState active;
  std::array<double, 2> volume{}, distal_pressure{};
};
StepInputs step_inputs(const BeatState& state, const StepRule& rule);

/// Sets the rates of `next` (velocity, acceleration, the law's, the distal
/// pressures') from its values and the step's inputs, and next.previous
/// from `before`. Linear, like step_inputs.
void complete_step(BeatState& next, const BeatState& before, const StepInputs& in,
                   const StepRule& rule);

/// Wall time (s) spent in each part of the steps.
struct BeatTimings
{
  double assembly = 0;     ///< residual, Jacobian, dR/dp and dV/du
  double linear_solve = 0; ///< factorisations and solves
  double coupling = 0;     ///< cavity volumes, circulation, Schur system
  double active_law = 0;   ///< electrical input and the law's new state
  double tangent_assembly = 0; ///< exact Jacobians, input derivatives, the law's tangent
  double tangent_solve = 0;    ///< the tangent's linear solves
  long factorisations = 0;     ///< of the Jacobian (a count)
};

/// How a parameter moves the contractility: d sigma_0 / d theta and
/// d k_0 / d theta per material point (dofs of the law's quadrature space,
/// ghosts included).
struct ContractilityDirection
{
  std::vector<double> sigma0, k0;
};

class HeartBeat
{
public:
  /// An InputError if an input file is missing or malformed.
  HeartBeat(const HeartModel& model, const Config& config);
  ~HeartBeat();

  /// Quasi-static inflation of the relaxed heart to the atrial pressures:
  /// the state before the first beat, at rest, t = 0.
  BeatState preload(const Config& config);

  /// The state dt after `state`; a ComputationError if Newton fails.
  BeatState advance(const BeatState& state, double dt);

  /// What follows each step that advance_adaptively takes, from `before` to
  /// `after` over h, before the next (a tangent of that step).
  using AfterStep = std::function<void(const BeatState& before, const BeatState& after, double h)>;

  /// advance over dt, in halves (recursively, at most `halvings` deep) where
  /// Newton fails, `after_step` after each step taken.
  BeatState advance_adaptively(const BeatState& state, double dt, int halvings,
                               const AfterStep& after_step = {});

  /// The tangent of advance (direct differentiation, paper eq. 11-12): for
  /// `after` = advance(before, dt) and the derivatives `d_before[j]` of
  /// `before` in parameter j, which moves the contractility in
  /// `directions[j]`, the derivatives of `after`. Differentiates the
  /// discrete step as computed: mechanics, active law, the cavity
  /// pressures' balance and the circulation. One exact Jacobian for all
  /// parameters. Collective.
  std::vector<BeatState> tangent(const BeatState& before, const BeatState& after,
                                 const std::vector<BeatState>& d_before,
                                 const std::vector<ContractilityDirection>& directions,
                                 double dt);

  /// sigma_0 and k_0 per material point (Pa; dofs of the law's space).
  void set_contractility(const std::vector<double>& sigma0, const std::vector<double>& k0);
  /// The segment label of each dof of the law's space (the segment of the
  /// point's cell), ghosts included.
  std::vector<int> segment_of_dofs() const;

  /// Sets the displacement, electrical input and fibre stress fields to
  /// those of `state` (for output).
  void show(const BeatState& state);

  /// Elastic plus kinetic energy of a state (J), in the displacement
  /// formulation (the mixed ones have no energy form). Collective.
  double mechanical_energy(const BeatState& state) const;

  const MechanicsProblem& problem() const { return *_problem; }
  const ActiveLaw& active_law() const { return *_law; }
  bool has_cavity(int c) const { return _cavities[c]; }
  bool prescribed_pressures() const { return !_prescribed.empty(); }
  const TimeScheme& scheme() const { return _scheme; }
  const BeatTimings& timings() const { return _timings; }

private:
  // In what follows dt is a step's effective dt (StepRule::effective_dt):
  // what the backward-Euler form of the step reads.

  /// Makes the step's inputs, the electrical input at t and the effective
  /// step dt the inputs of the forms: what a step to t reads.
  void bind_step(const StepInputs& in, double t, double dt);
  /// The Schur system of the cavity pressures (identity rows where a cavity
  /// is absent or its pressure prescribed), for outflows q, dV/du g and
  /// x = K^-1 dR/dp.
  std::array<std::array<double, 2>, 2> pressure_system(const std::array<Outflow, 2>& q,
                                                       const std::vector<dolfinx::la::Vector<double>>& g,
                                                       const std::vector<dolfinx::la::Vector<double>>& x,
                                                       double dt) const;
  /// out = -y - sum_c x_c dp_c over the cavities present: the mechanics'
  /// part of the Schur complement's solution, for K y = b and K x_c = dR/dp_c.
  void schur_solution(const dolfinx::la::Vector<double>& y,
                      const std::vector<dolfinx::la::Vector<double>>& x,
                      const std::array<double, 2>& dp, std::span<double> out) const;
  /// The cavity pressure of a step ending at t that Newton starts from.
  double pressure_guess(int c, const CavityState& before, double t) const;
  /// Assembles the Jacobian at the current u and keeps its factorisation,
  /// in the step to t.
  void factorise(double t, double dt);
  /// Makes K and g_c the Jacobian Newton keeps: its values copied into the
  /// matrix the solver factorises, so that K can be assembled again (the
  /// tangent's exact K is refined against the kept one), factorised by the
  /// solve of `B` into `X` (`what` names it in an error). Kept for the step
  /// to t, of effective step dt, once that solve has succeeded.
  void keep_factorisation(Mat K, const std::vector<dolfinx::la::Vector<double>>& g, double t,
                          double dt, const std::vector<dolfinx::la::Vector<double>>& B,
                          std::vector<dolfinx::la::Vector<double>>& X, const std::string& what);
  /// dR/dp_c into L[c] and dV_c/du into g[c] at the current u, for the
  /// cavities present, zero at the Dirichlet dofs.
  void assemble_cavity_vectors(std::vector<dolfinx::la::Vector<double>>& L,
                               std::vector<dolfinx::la::Vector<double>>& g) const;
  /// X = K^-1 B for the exact Jacobian K (in _K) of the converged
  /// step, by the tangent's solver; g_c = dV_c/du there (kept by Newton with
  /// a fresh factorisation).
  std::vector<dolfinx::la::Vector<double>> solve_exact(const std::vector<dolfinx::la::Vector<double>>& B,
                                                       const std::vector<dolfinx::la::Vector<double>>& g,
                                                       double t, double dt);
  /// X = K^-1 B by iterative refinement of the solves of the kept
  /// factorisation (Newton's, of this step); false when a sweep contracts
  /// too little. Collective.
  bool refine(const std::vector<dolfinx::la::Vector<double>>& B,
              std::vector<dolfinx::la::Vector<double>>& X);
  /// The cavity at the end of a step of effective length dt from the
  /// inputs `in`, with its volume, pressure and outflow.
  CavityState cavity_after(int c, const CavityState& before, const StepInputs& in, double volume,
                           double pressure, const Outflow& q, double dt) const;

  const HeartModel& _model;
  TimeScheme _scheme;
  MechanicsParameters _parameters;
  std::unique_ptr<ActiveLaw> _law;
  std::unique_ptr<MechanicsProblem> _problem;
  std::vector<Circulation> _circulation;
  std::vector<TimeSeries> _prescribed; ///< cavity pressures, if prescribed
  Activation _activation;
  std::array<bool, 2> _cavities;
  NewtonSettings _newton;
  std::shared_ptr<dolfinx::fem::Form<double>> _pressure_load[2], _volume_derivative[2];
  std::unique_ptr<CavityVolumes> _volumes;
  /// The Jacobian as assembled (Newton's, or the tangent's exact one of the
  /// converged step) and as factorised.
  std::unique_ptr<FormMatrix> _K;
  std::unique_ptr<dolfinx::la::petsc::Matrix> _K_factorised;
  std::unique_ptr<dolfinx::la::petsc::KrylovSolver> _ksp;
  /// GAMG's rigid-body modes (solver.linear = "gamg", the displacement
  /// formulation), set on the matrix it solves with.
  MatNullSpace _near_null_space = nullptr;
  /// The kept factorisation: the step it was made in (its end time) and that
  /// step's effective dt; with it, dV_c/du and x_c = K^-1 dR/dp_c.
  struct Factorised
  {
    double t, dt;
  };
  std::optional<Factorised> _factorised;
  std::vector<dolfinx::la::Vector<double>> _g, _x;
  /// The tangent: the step's linearisation in its inputs.
  std::unique_ptr<StepLinearisation> _linearisation;
  std::string _tangent_solver; ///< "lu" or "refinement"
  BeatTimings _timings;
};
} // namespace heart
