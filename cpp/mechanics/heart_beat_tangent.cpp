// The tangent of one step of the beat (HeartBeat::tangent): the derivative of
// the discrete step in a parameter theta that moves the contractility.
//
// The step solves R(u, p; y^, theta) = 0 with the balances
// G_c = V_c(u) - V_c^ + dt Q_c(p_c, P_d^) = 0, where y^ are the step's inputs
// (StepInputs: the state before the step under the time scheme's rule, a
// linear map, so y^' is the same map of the state's tangent) and dt the
// rule's effective step. Differentiating, with ' = d/dtheta:
//   K u' + sum_c L_c p_c' = -b,   b = dR/dy^ y^' + dR/dtheta,
//   g_c . u' + dt (dQ_c/dp p_c' + dQ_c/dP_d P_d^') - V_c^' = 0,
// K = dR/du and L_c = dR/dp_c at the converged step, g_c = dV_c/du. The same
// Schur complement as Newton's: u' = -y - sum_c x_c p_c' with K y = b and
// K x_c = L_c, and sum_d (dt dQ_c/dp delta_cd - g_c . x_d) p_d'
// = V_c^' - dt dQ_c/dP_d P_d^' + g_c . y. Then the law's new state from its
// derivatives, the circulation's pressures from their partial derivatives,
// and the rates by the rule (complete_step, linear too). With prescribed
// pressures p' = 0. The derivatives in the step's inputs (b and the law's)
// come from StepLinearisation: the residual's matrices and the law's
// pointwise partials, made once per step for all parameters.
//
// Newton ends on a kept, stale factorisation; the tangent needs the exact K.
// All its right-hand sides (the L_c and every parameter's b) are solved at
// once, as one block: "lu" factorises K afresh (Newton keeps it for the next
// step); "refinement" refines the kept factorisation's block solves against
// K, and factorises afresh only when the kept one is too far from K for the
// refinement to contract fast.
#include "io/stopwatch.h"
#include "mechanics/block_solve.h"
#include "mechanics/dof_vectors.h"
#include "mechanics/heart_beat.h"
#include "mechanics/newton_solver.h"

#include <dolfinx/fem/petsc.h>
#include <algorithm>
#include <fmt/format.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The refinement's stopping point: an estimated error below this fraction
/// of the solution in every column (a fresh factorisation's solve reaches
/// about 1e-14; the finite-difference checks resolve 1e-9), and the slowest
/// contraction per sweep for which it goes on (a fresh factorisation costs
/// about ten sweeps).
constexpr double refined_to = 1e-11, slowest_contraction = 1e-2;
constexpr int most_sweeps = 6;
/// An iterative solver's relative tolerance in the tangent's solves: there
/// its error is the direct solver's (1e-8 of the derivative; 3e-8 at 1e-10).
constexpr double tangent_rtol = 1e-12;

double max_relative(const std::vector<la::Vector<double>>& d, const std::vector<la::Vector<double>>& x)
{
  double worst = 0;
  for (std::size_t j = 0; j < d.size(); ++j)
  {
    const double size = la::norm(x[j]);
    if (size > 0)
      worst = std::max(worst, la::norm(d[j]) / size);
  }
  return worst;
}
} // namespace

BeatState zero_tangent(const BeatState& s)
{
  const auto zeros = [](const std::vector<double>& v) { return std::vector<double>(v.size(), 0.0); };
  BeatState d;
  d.t = s.t;
  d.u = zeros(s.u);
  d.v = zeros(s.v);
  d.a = zeros(s.a);
  d.p = zeros(s.p);
  d.active = {zeros(s.active.kc),      zeros(s.active.tauc),     zeros(s.active.ec),
              zeros(s.active.ec_rate), {},                       zeros(s.active.kc_rate),
              zeros(s.active.tauc_rate)};
  d.cavity = {CavityState{}, CavityState{}};
  const PreviousStep& b = s.previous;
  d.previous = {zeros(b.u), zeros(b.v), zeros(b.kc), zeros(b.tauc), zeros(b.ec), {}, {}, b.dt};
  return d;
}

std::vector<BeatState> HeartBeat::tangent(const BeatState& s, const BeatState& next,
                                          const std::vector<BeatState>& ds,
                                          const std::vector<ContractilityDirection>& directions,
                                          double h)
{
  if (directions.size() != ds.size())
    throw std::logic_error(fmt::format("the tangent: {} parameters' states but {} directions",
                                       ds.size(), directions.size()));
  const StepRule rule = _scheme.rule(h, s.previous.dt);
  const double dt = rule.effective_dt();
  const StepInputs in = step_inputs(s, rule);
  bind_step(in, next.t, dt);
  _problem->set_solution(next.u, next.p);
  _problem->set("lv_pressure", _cavities[0] ? next.cavity[0].pressure : 0);
  _problem->set("rv_pressure", _cavities[1] ? next.cavity[1].pressure : 0);
  // The right-hand sides with the exact K of the converged step: the L_c
  // (x_c = K^-1 L_c), then each parameter's b (y = K^-1 b), and the g_c.
  std::vector<la::Vector<double>> B(2, _problem->solution_vector()), g(B);
  std::vector<StepInputs> d_in;
  for (const BeatState& d : ds)
    d_in.push_back(step_inputs(d, rule));
  {
    Stopwatch watch(_timings.tangent_assembly);
    _problem->jacobian(*_K); // Newton's own is kept factorised, if needed
    assemble_cavity_vectors(B, g);
    if (!_linearisation) // made on first use: a forward beat needs none of it
      _linearisation = std::make_unique<StepLinearisation>(*_problem, *_law);
    _linearisation->assemble(dt);
    for (std::size_t j = 0; j < ds.size(); ++j)
    {
      B.push_back(_problem->solution_vector());
      _linearisation->residual_derivative(
          d_in[j].u, d_in[j].v, {d_in[j].active, directions[j].sigma0, directions[j].k0}, B.back());
    }
  }
  const std::vector<la::Vector<double>> solution = solve_exact(B, g, next.t, dt);
  const std::vector<la::Vector<double>> x(solution.begin(), solution.begin() + 2);

  const bool windkessel = _prescribed.empty();
  std::array<Outflow, 2> q{};
  for (int c = 0; c < 2; ++c)
    if (_cavities[c] and windkessel)
      q[c] = _circulation[c].outflow(next.cavity[c].pressure, in.distal_pressure[c], dt);
  const auto S = pressure_system(q, g, x, dt);

  la::Vector<double> u_dot = _problem->solution_vector();
  std::vector<BeatState> dnext(ds.size());
  for (std::size_t j = 0; j < ds.size(); ++j)
  {
    const BeatState& d = ds[j];
    const StepInputs& d_inputs = d_in[j];
    BeatState& dn = dnext[j];
    const LawInputDirection law_dot = {d_inputs.active, directions[j].sigma0, directions[j].k0};
    const la::Vector<double>& y = solution[2 + j];
    std::array<double, 2> rhs = {0, 0};
    for (int c = 0; c < 2; ++c)
      if (_cavities[c] and windkessel)
        rhs[c] = d_inputs.volume[c] - dt * q[c].dQ_dPd * d_inputs.distal_pressure[c]
                 + la::inner_product(g[c], y);
    const std::array<double, 2> dp = solve_2x2(S, rhs);

    const auto U = u_dot.mutable_array();
    schur_solution(y, x, dp, U);
    dn.u = _problem->displacement_part(U);
    dn.p = _problem->pressure_part(U);
    {
      Stopwatch watch(_timings.tangent_assembly);
      dn.active = _linearisation->state_derivative(u_dot, law_dot);
    }
    for (int c = 0; c < 2; ++c)
    {
      dn.cavity[c] = d.cavity[c];
      if (!_cavities[c])
        continue;
      CavityState& dc = dn.cavity[c];
      dc.volume = la::inner_product(g[c], u_dot);
      dc.pressure = dp[c];
      if (windkessel)
      {
        const double dPd = d_inputs.distal_pressure[c];
        dc.outflow = q[c].dQ_dP * dp[c] + q[c].dQ_dPd * dPd;
        const double Q = next.cavity[c].outflow;
        const PressurePartials ar = _circulation[c].arterial_pressure_partials(Q, dt);
        const PressurePartials dist = _circulation[c].distal_pressure_partials(Q, dt);
        dc.arterial_pressure = ar.dQ * dc.outflow + ar.dPd * dPd;
        dc.distal_pressure = dist.dQ * dc.outflow + dist.dPd * dPd;
      }
      else
        dc.outflow = (d_inputs.volume[c] - dc.volume) / dt;
    }
    complete_step(dn, d, d_inputs, rule);
  }
  return dnext;
}

std::vector<la::Vector<double>> HeartBeat::solve_exact(const std::vector<la::Vector<double>>& B,
                                                       const std::vector<la::Vector<double>>& g,
                                                       double t, double dt)
{
  Stopwatch watch(_timings.tangent_solve);
  const TighterTolerance tight(_ksp->ksp(), tangent_rtol);
  std::vector<la::Vector<double>> X(B.size(), _problem->solution_vector());
  // Only a factorisation Newton made in this step is near enough to K: an
  // older one contracts by a few percent per sweep at best.
  if (_tangent_solver == "refinement" and _factorised and _factorised->t == t
      and _factorised->dt == dt and refine(B, X))
    return X;
  // A fresh factorisation of K, which Newton keeps with its g_c and x_c.
  keep_factorisation(_K->mat(), g, t, dt, B, X, fmt::format("time {:.4f} s: the tangent", t));
  for (int c = 0; c < 2; ++c)
    std::ranges::copy(X[c].array(), _x[c].mutable_array().begin());
  return X;
}

bool HeartBeat::refine(const std::vector<la::Vector<double>>& B, std::vector<la::Vector<double>>& X)
{
  // X_k+1 = X_k + M^-1 (B - K X_k), M the kept factorisation: each sweep
  // multiplies the error by I - M^-1 K.
  std::vector<la::Vector<double>> R(B), D(X);
  double last = 1;
  for (int sweep = 0; sweep < most_sweeps; ++sweep)
  {
    solve_block(_ksp->ksp(), R, D, "the tangent's refinement");
    for (std::size_t j = 0; j < X.size(); ++j)
      std::ranges::transform(X[j].array(), D[j].array(), X[j].mutable_array().begin(), std::plus<>());
    // The error left is about c / (1 - c) times the last change, for a
    // contraction c per sweep.
    const double change = max_relative(D, X), contraction = sweep == 0 ? 1 : change / last;
    if (change == 0
        or (contraction <= slowest_contraction and change * contraction / (1 - contraction) <= refined_to))
      return true;
    if (sweep > 0 and contraction > slowest_contraction)
      return false;
    last = change;
    for (std::size_t j = 0; j < X.size(); ++j)
    {
      auto x = wrap(X[j]), r = wrap(R[j]);
      PetscCallAbort(PETSC_COMM_WORLD, MatMult(_K->mat(), x.vec(), r.vec()));
      R[j].scatter_fwd();
      std::ranges::transform(B[j].array(), R[j].array(), R[j].mutable_array().begin(), std::minus<>());
    }
  }
  return false;
}
} // namespace heart
