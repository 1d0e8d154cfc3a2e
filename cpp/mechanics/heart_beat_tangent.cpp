// The tangent of one step of the beat (HeartBeat::tangent): the derivative of
// the discrete step in a parameter theta that moves the contractility.
//
// The step solves R(u, p; y_n, theta) = 0 with the balances
// G_c = V_c(u) - V_c^n + dt Q_c(p_c, P_d^n) = 0, where y_n is the state before
// the step. Differentiating, with ' = d/dtheta:
//   K u' + sum_c L_c p_c' = -b,   b = dR/dy_n y_n' + dR/dtheta,
//   g_c . u' + dt (dQ_c/dp p_c' + dQ_c/dP_d P_d^n') - V_c^n' = 0,
// K = dR/du and L_c = dR/dp_c at the converged step, g_c = dV_c/du. The same
// Schur complement as Newton's: u' = -y - sum_c x_c p_c' with K y = b and
// K x_c = L_c, and sum_d (dt dQ_c/dp delta_cd - g_c . x_d) p_d'
// = V_c^n' - dt dQ_c/dP_d P_d^n' + g_c . y. Then v' = (u' - u_n')/dt, the
// law's new state from its derivatives, and the circulation's pressures from
// their partial derivatives. With prescribed pressures p' = 0. The
// derivatives in the step's inputs (b and the law's) are the matrices of
// StepLinearisation, assembled once per step for all parameters.
//
// Newton ends on a kept, stale factorisation; the tangent needs the exact K:
// "lu" factorises it afresh (Newton keeps it for the next step), "krylov"
// assembles it and solves by GMRES preconditioned by the stale
// factorisation.
#include "io/stopwatch.h"
#include "mechanics/dof_vectors.h"
#include "mechanics/heart_beat.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The preconditioner of the "krylov" tangent: a solve with Newton's kept
/// factorisation.
PetscErrorCode apply_kept_factorisation(PC pc, Vec x, Vec y)
{
  void* context;
  PetscCall(PCShellGetContext(pc, &context));
  PetscCall(KSPSolve(static_cast<KSP>(context), x, y));
  return 0;
}

} // namespace

BeatState zero_tangent(const BeatState& s)
{
  const auto zeros = [](const std::vector<double>& v) { return std::vector<double>(v.size(), 0.0); };
  BeatState d;
  d.t = s.t;
  d.u = zeros(s.u);
  d.v = zeros(s.v);
  d.active = {zeros(s.active.kc), zeros(s.active.tauc), zeros(s.active.ec),
              zeros(s.active.ec_rate), {}};
  d.cavity = {CavityState{0, 0, 0, 0, 0, Phase::filling}, CavityState{0, 0, 0, 0, 0, Phase::filling}};
  return d;
}

std::vector<BeatState> HeartBeat::tangent(const BeatState& s, const BeatState& next,
                                          const std::vector<BeatState>& ds,
                                          const std::vector<ContractilityDirection>& directions,
                                          double dt)
{
  bind_step(s, next.t, dt);
  copy(next.u, *_problem->u);
  _problem->set("lv_pressure", _cavities[0] ? next.cavity[0].pressure : 0);
  _problem->set("rv_pressure", _cavities[1] ? next.cavity[1].pressure : 0);
  const auto map = _x[0].map();

  // The exact linearisation at the converged step: K, x_c = K^-1 L_c, g_c.
  std::function<void(la::Vector<double>&, la::Vector<double>&)> solve;
  std::vector<la::Vector<double>>* g = &_g;
  std::vector<la::Vector<double>>* x = &_x;
  std::vector<la::Vector<double>> g_exact, x_exact;
  if (_tangent_solver == "lu" or !_factorised_dt)
  {
    factorise(dt);
    solve = [this](la::Vector<double>& y, la::Vector<double>& b)
    {
      auto y_petsc = wrap(y), b_petsc = wrap(b);
      solve_checked(_ksp->ksp(), b_petsc.vec(), y_petsc.vec(), "the tangent");
      y.scatter_fwd();
    };
  }
  else
  {
    if (!_K_exact)
    {
      _K_exact = std::make_unique<la::petsc::Matrix>(_problem->create_matrix("baij"), false);
      _tangent_ksp = std::make_unique<la::petsc::KrylovSolver>(_model.mesh->comm());
      KSP ksp = _tangent_ksp->ksp();
      KSPSetType(ksp, KSPGMRES);
      KSPSetTolerances(ksp, 1e-12, 1e-300, PETSC_DEFAULT, 200);
      PC pc;
      KSPGetPC(ksp, &pc);
      PCSetType(pc, PCSHELL);
      PCShellSetApply(pc, apply_kept_factorisation);
      PCShellSetContext(pc, _ksp->ksp());
    }
    {
      Stopwatch watch(_timings.tangent_assembly);
      _problem->jacobian(_K_exact->mat());
    }
    _tangent_ksp->set_operator(_K_exact->mat());
    solve = [this](la::Vector<double>& y, la::Vector<double>& b)
    {
      auto y_petsc = wrap(y), b_petsc = wrap(b);
      solve_checked(_tangent_ksp->ksp(), b_petsc.vec(), y_petsc.vec(), "the tangent's GMRES");
      y.scatter_fwd();
    };
    std::vector<la::Vector<double>> L(2, la::Vector<double>(map, 3));
    g_exact = std::vector<la::Vector<double>>(2, la::Vector<double>(map, 3));
    x_exact = std::vector<la::Vector<double>>(2, la::Vector<double>(map, 3));
    {
      Stopwatch watch(_timings.tangent_assembly);
      assemble_cavity_vectors(L, g_exact);
    }
    Stopwatch watch(_timings.tangent_solve);
    for (int c = 0; c < 2; ++c)
      if (_cavities[c])
        solve(x_exact[c], L[c]);
    g = &g_exact;
    x = &x_exact;
  }

  const bool windkessel = _prescribed.empty();
  std::array<Outflow, 2> q{};
  for (int c = 0; c < 2; ++c)
    if (_cavities[c] and windkessel)
      q[c] = _circulation[c].outflow(next.cavity[c].pressure, s.cavity[c].distal_pressure, dt);
  const auto S = pressure_system(q, *g, *x, dt);

  {
    Stopwatch watch(_timings.tangent_assembly);
    if (!_linearisation) // made on first use: a forward beat needs none of it
      _linearisation = std::make_unique<StepLinearisation>(*_problem, *_law);
    _linearisation->assemble(dt);
  }
  la::Vector<double> b(map, 3), y(map, 3), u_dot(map, 3);
  std::vector<BeatState> dnext(ds.size());
  for (std::size_t j = 0; j < ds.size(); ++j)
  {
    const BeatState& d = ds[j];
    BeatState& dn = dnext[j];
    const LawInputDirection law_dot = {d.active, directions[j].sigma0, directions[j].k0};
    {
      Stopwatch watch(_timings.tangent_assembly);
      _linearisation->residual_derivative(d.u, d.v, law_dot, b);
    }
    {
      Stopwatch watch(_timings.tangent_solve);
      solve(y, b);
    }
    std::array<double, 2> rhs = {0, 0};
    for (int c = 0; c < 2; ++c)
      if (_cavities[c] and windkessel)
        rhs[c] = d.cavity[c].volume - dt * q[c].dQ_dPd * d.cavity[c].distal_pressure
                 + la::inner_product((*g)[c], y);
    const std::array<double, 2> dp = solve_2x2(S, rhs);

    const auto Y = y.array();
    auto U = u_dot.mutable_array();
    for (std::size_t i = 0; i < Y.size(); ++i)
    {
      U[i] = -Y[i];
      for (int c = 0; c < 2; ++c)
        if (_cavities[c])
          U[i] -= (*x)[c].array()[i] * dp[c];
    }
    dn.u.assign(U.begin(), U.end());
    dn.v = difference_quotient(dn.u, d.u, dt);
    {
      Stopwatch watch(_timings.tangent_assembly);
      dn.active = _linearisation->state_derivative(u_dot, law_dot);
      dn.active.ec_rate = difference_quotient(dn.active.ec, d.active.ec, dt);
    }
    for (int c = 0; c < 2; ++c)
    {
      dn.cavity[c] = d.cavity[c];
      if (!_cavities[c])
        continue;
      CavityState& dc = dn.cavity[c];
      dc.volume = la::inner_product((*g)[c], u_dot);
      dc.pressure = dp[c];
      if (windkessel)
      {
        const double dPd = d.cavity[c].distal_pressure;
        dc.outflow = q[c].dQ_dP * dp[c] + q[c].dQ_dPd * dPd;
        const double Q = next.cavity[c].outflow;
        const PressurePartials ar = _circulation[c].arterial_pressure_partials(Q, dt);
        const PressurePartials dist = _circulation[c].distal_pressure_partials(Q, dt);
        dc.arterial_pressure = ar.dQ * dc.outflow + ar.dPd * dPd;
        dc.distal_pressure = dist.dQ * dc.outflow + dist.dPd * dPd;
      }
      else
        dc.outflow = (d.cavity[c].volume - dc.volume) / dt;
    }
  }
  return dnext;
}
} // namespace heart
