#include "mechanics/heart_beat.h"
#include "io/units.h"
#include "geometry/boundary_tags.h"
#include "io/csv_table.h"
#include "io/stopwatch.h"
#include "mechanics/block_solve.h"
#include "mechanics/dof_vectors.h"
#include "mechanics/load_stepping.h"

#include <cavity_volume_p1.h>
#include <cavity_volume_p2.h>
#include <cmath>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

namespace
{
using units::kpa, units::ml, units::mmhg;

/// GMRES's relative tolerance in Newton's solves. Newton iterates with a
/// kept, inexact Jacobian and refactorises when an iteration reduces the
/// residual by less than a factor 2, so a solve need only be an order more
/// accurate than that. On the default heart (stabilised P1/P1, 2 ranks) the
/// beat at 1e-1 is the one at 1e-8 (EF to 1e-10) with 16 % more Newton
/// iterations, in a quarter of the time; 1e-3 takes 1.5 times as long, and
/// 3e-1 needs 1.4 times the iterations. The tangent tightens it
/// (HeartBeat::solve_exact).
constexpr double newton_gmres_rtol = 1e-1;

CirculationParameters circulation(const Config& c, const std::string& side)
{
  const auto get = [&](const std::string& key) { return c.real("circulation." + side + "_" + key); };
  return {get("rp_mmhg_s_per_ml") * mmhg / ml, get("rc_mmhg_s_per_ml") * mmhg / ml,
          get("c_ml_per_mmhg") * ml / mmhg,    get("psv_kpa") * kpa,
          get("pat_kpa") * kpa,                c.real("circulation.valve_conductance_ml_per_s_per_kpa") * ml / kpa};
}

/// The cavity pressures of circulation.pressure_file (Pa), LV then RV; none
/// unless circulation.mode = "prescribed".
std::vector<TimeSeries> read_prescribed_pressures(const Config& c, bool has_rv)
{
  if (c.string("circulation.mode") != "prescribed")
    return {};
  const std::string key = "circulation.pressure_file";
  std::vector<std::string> columns = {"t_s", "p_lv_kpa"};
  if (has_rv)
    columns.push_back("p_rv_kpa");
  const CsvTable table = CsvTable::read(c.string(key), columns, key);
  const double period = c.real("time.period_ms") * units::ms;
  const char* names[2] = {"p_lv_kpa", "p_rv_kpa"};
  std::vector<TimeSeries> p;
  for (int c = 0; c < 2; ++c)
  {
    std::vector<double> values(table.rows(), 0.0); // an absent RV: none
    if (c == 0 or has_rv)
      for (std::size_t k = 0; k < values.size(); ++k)
        values[k] = table.column(names[c])[k] * kpa;
    p.emplace_back(table.column("t_s"), values, period, key);
  }
  return p;
}

/// The phase after a step whose outflow has this sign (valves open), or
/// none (both closed).
Phase next_phase(Phase before, int outflow_sign)
{
  if (outflow_sign > 0)
    return Phase::ejection;
  if (outflow_sign < 0)
    return Phase::filling;
  if (before == Phase::filling)
    return Phase::isovolumetric_contraction;
  if (before == Phase::ejection)
    return Phase::isovolumetric_relaxation;
  return before;
}
} // namespace

std::array<double, 2> solve_2x2(const std::array<std::array<double, 2>, 2>& S,
                                const std::array<double, 2>& b)
{
  const double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
  return {(b[0] * S[1][1] - S[0][1] * b[1]) / det, (S[0][0] * b[1] - S[1][0] * b[0]) / det};
}

const char* phase_name(Phase p)
{
  constexpr const char* names[] = {"filling", "isovolumetric_contraction", "ejection",
                                   "isovolumetric_relaxation"};
  return names[int(p)];
}

HeartBeat::HeartBeat(const HeartModel& model, const Config& config)
    : _model(model), _scheme(config), _parameters(MechanicsParameters::from_config(config)),
      _activation(config, model), _newton(NewtonSettings::from_config(config))
{
  _law = std::make_unique<ActiveLaw>(model, _parameters.degree,
                                     ActiveLawParameters::from_config(config));
  // sigma_0 and k_0 per material point, from the segment values.
  const Contractility configured = configured_contractility(config, segment_of_dofs());
  set_contractility(configured.sigma0, configured.k0);

  _problem = std::make_unique<MechanicsProblem>(model, _parameters, _law.get());
  _problem->set_bcs(base_condition(*_problem, config.string("boundary.base")));
  _problem->set("viscous_weight", _scheme.viscous_weight());

  _cavities = {has_facets(model, tags::lv_endocardium), has_facets(model, tags::rv_endocardium)};
  // Backward Euler keeps the exact decay of the Windkessel over a step of
  // constant flow; a second-order rule needs its own step.
  const bool exact_decay = !_scheme.second_order();
  _circulation = {Circulation(circulation(config, "lv"), exact_decay),
                  Circulation(circulation(config, "rv"), exact_decay)};
  _prescribed = read_prescribed_pressures(config, _cavities[1]);

  // dR/dp and dV/du of each cavity: dV/du on the displacement's space
  // (forms/cavity_volume.py), placed in the solution's.
  const StepForms step = _problem->step_forms();
  const ufcx_form* load[2] = {step.lv_pressure_load, step.rv_pressure_load};
  const bool p2 = _parameters.degree == 2;
  const ufcx_form* dvol[2]
      = {p2 ? form_cavity_volume_p2_lv_cavity_derivative : form_cavity_volume_p1_lv_cavity_derivative,
         p2 ? form_cavity_volume_p2_rv_cavity_derivative : form_cavity_volume_p1_rv_cavity_derivative};
  const auto vector = [](const std::array<double, 3>& v)
  { return std::make_shared<const fem::Constant<double>>(std::vector<double>(v.begin(), v.end())); };
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> plane
      = {{"base_point", vector(model.base_point)}, {"base_normal", vector(model.base_normal)}};
  const std::map<fem::IntegralType, const mesh::MeshTags<int>*> facets
      = {{fem::IntegralType::exterior_facet, model.boundary.get()}};
  const auto V = _problem->space();
  for (int c = 0; c < 2; ++c)
  {
    _pressure_load[c] = _problem->bind(*load[c], {_problem->solution_space()});
    _volume_derivative[c] = std::make_shared<fem::Form<double>>(
        fem::create_form<double>(*dvol[c], {V}, {{"u", _problem->u}}, plane, facets));
  }
  _volumes = std::make_unique<CavityVolumes>(model, _problem->u);
  _K = std::make_unique<FormMatrix>(_problem->jacobian_matrix());
  _ksp = std::make_unique<la::petsc::KrylovSolver>(model.mesh->comm());
  if (_newton.linear == "mumps")
    use_direct_solver(_ksp->ksp(), "beat_");
  else
    _near_null_space = use_iterative_solver(_ksp->ksp(), *_problem, "beat_", newton_gmres_rtol);
  for (int c = 0; c < 2; ++c)
  {
    _g.push_back(_problem->solution_vector());
    _x.push_back(_problem->solution_vector());
  }
  _tangent_solver = config.string("estimation.tangent_solver");
}

HeartBeat::~HeartBeat()
{
  if (_near_null_space)
    MatNullSpaceDestroy(&_near_null_space);
}

void HeartBeat::set_contractility(const std::vector<double>& sigma0, const std::vector<double>& k0)
{
  copy(sigma0, *_law->sigma0);
  copy(k0, *_law->k0);
}

std::vector<int> HeartBeat::segment_of_dofs() const
{
  return cell_label_of_points(*_model.segment, *_law->sigma0);
}

PreviousStep previous_step(const BeatState& s, double dt)
{
  return {s.u,
          s.v,
          s.active.kc,
          s.active.tauc,
          s.active.ec,
          {s.cavity[0].volume, s.cavity[1].volume},
          {s.cavity[0].distal_pressure, s.cavity[1].distal_pressure},
          dt};
}

StepInputs step_inputs(const BeatState& s, const StepRule& rule)
{
  const PreviousStep& b = s.previous;
  StepInputs in;
  in.u = rule.history(s.u, b.u, s.v);
  in.v = rule.history(s.v, b.v, s.a);
  in.active.kc = rule.history(s.active.kc, b.kc, s.active.kc_rate);
  in.active.tauc = rule.history(s.active.tauc, b.tauc, s.active.tauc_rate);
  in.active.ec = rule.history(s.active.ec, b.ec, s.active.ec_rate);
  in.active.ec_rate = rule.extrapolated_rate(s.active.ec, b.ec, s.active.ec_rate);
  in.active.stress = s.active.stress;
  for (int c = 0; c < 2; ++c)
  {
    const CavityState& cavity = s.cavity[c];
    in.volume[c] = rule.history(cavity.volume, b.volume[c], -cavity.outflow);
    in.distal_pressure[c] = rule.history(cavity.distal_pressure, b.distal_pressure[c], cavity.distal_rate);
  }
  return in;
}

void complete_step(BeatState& next, const BeatState& before, const StepInputs& in,
                   const StepRule& rule)
{
  next.v = rule.rate(next.u, in.u);
  next.a = rule.rate(next.v, in.v);
  next.active.kc_rate = rule.rate(next.active.kc, in.active.kc);
  next.active.tauc_rate = rule.rate(next.active.tauc, in.active.tauc);
  next.active.ec_rate = rule.rate(next.active.ec, in.active.ec);
  for (int c = 0; c < 2; ++c)
    next.cavity[c].distal_rate = rule.rate(next.cavity[c].distal_pressure, in.distal_pressure[c]);
  next.previous = previous_step(before, rule.h);
}

void HeartBeat::bind_step(const StepInputs& in, double t, double dt)
{
  {
    Stopwatch watch(_timings.active_law);
    _law->load(in.active);
    _activation.fill(*_law->activation, t);
  }
  copy(in.u, *_problem->u_prev);
  copy(in.v, *_problem->v_prev);
  _law->set_time_step(dt); // the law's dt is the forms' dt
}

std::array<std::array<double, 2>, 2>
HeartBeat::pressure_system(const std::array<Outflow, 2>& q, const std::vector<la::Vector<double>>& g,
                           const std::vector<la::Vector<double>>& x, double dt) const
{
  std::array<std::array<double, 2>, 2> S = {{{1, 0}, {0, 1}}};
  for (int c = 0; c < 2; ++c)
    if (_cavities[c] and _prescribed.empty())
      for (int d = 0; d < 2; ++d)
        if (_cavities[d])
          S[c][d] = (c == d ? dt * q[c].dQ_dP : 0) - la::inner_product(g[c], x[d]);
  return S;
}

double HeartBeat::pressure_guess(int c, const CavityState& before, double t) const
{
  return _prescribed.empty() ? before.pressure : _prescribed[c](t);
}

BeatState HeartBeat::preload(const Config& config)
{
  BeatState s;
  const char* side[2] = {"lv", "rv"};
  for (int c = 0; c < 2; ++c)
  {
    CavityState& cavity = s.cavity[c];
    cavity.pressure = _prescribed.empty()
                          ? config.real(fmt::format("circulation.{}_pat_kpa", side[c])) * kpa
                          : _prescribed[c](0);
    cavity.distal_pressure = config.real(fmt::format("circulation.{}_par0_kpa", side[c])) * kpa;
    cavity.arterial_pressure = _prescribed.empty() ? cavity.distal_pressure : NAN;
  }
  // Quasi-static, passive (relaxed muscle).
  MechanicsProblem quasi_static(_model, _parameters);
  quasi_static.set_bcs(base_condition(quasi_static, config.string("boundary.base")));
  NewtonSolver newton(quasi_static, _newton);
  ramp_loads(quasi_static, newton,
             {_cavities[0] ? s.cavity[0].pressure : 0, _cavities[1] ? s.cavity[1].pressure : 0, 0},
             config.integer("time.preload_steps"), config.real("solver.min_step_fraction"),
             [](const ConvergedStep&) {});
  const auto u = quasi_static.u->x()->array();
  s.u.assign(u.begin(), u.end());
  s.v.assign(u.size(), 0.0);
  s.a = s.v; // at rest, in equilibrium
  s.p = quasi_static.pressure_part(quasi_static.solution->x()->array());
  _problem->set_solution(s.u, s.p);
  s.active = _law->relaxed(_problem->u);
  const Volumes v = _volumes->measure();
  s.cavity[0].volume = v.lv_cavity;
  s.cavity[1].volume = v.rv_cavity;
  for (int c = 0; c < 2; ++c)
    if (_prescribed.empty() and _cavities[c])
      s.cavity[c].distal_rate = _circulation[c].distal_rate(0, s.cavity[c].distal_pressure);
  // No past: a first step reads none of it (time_scheme.h).
  s.previous = previous_step(s, 0);
  return s;
}

void HeartBeat::assemble_cavity_vectors(std::vector<la::Vector<double>>& L,
                                        std::vector<la::Vector<double>>& g) const
{
  const auto assembled = [](la::Vector<double>& b, const fem::Form<double>& form)
  {
    b.set(0);
    fem::assemble_vector(b.mutable_array(), form);
    b.scatter_rev(std::plus<double>());
  };
  la::Vector<double> dV_du(_problem->space()->dofmap()->index_map, 3);
  for (int c = 0; c < 2; ++c)
  {
    if (!_cavities[c])
      continue;
    assembled(L[c], *_pressure_load[c]);
    assembled(dV_du, *_volume_derivative[c]);
    g[c].set(0);
    _problem->join(dV_du.array(), {}, g[c].mutable_array());
    for (auto* b : {&L[c], &g[c]})
      fem::set_bc<double>(b->mutable_array(), _problem->bcs(), 0.0);
  }
}

void HeartBeat::factorise(double t, double dt)
{
  std::vector<la::Vector<double>> L(2, _problem->solution_vector()), g(L);
  {
    Stopwatch watch(_timings.assembly);
    _problem->jacobian(*_K);
    assemble_cavity_vectors(L, g);
  }
  Stopwatch watch(_timings.linear_solve);
  keep_factorisation(_K->mat(), g, t, dt, L, _x,
                     fmt::format("time {:.4f} s: the pressure load's response", t));
}

void HeartBeat::keep_factorisation(Mat K, const std::vector<la::Vector<double>>& g, double t,
                                   double dt, const std::vector<la::Vector<double>>& B,
                                   std::vector<la::Vector<double>>& X, const std::string& what)
{
  ++_timings.factorisations;
  _factorised.reset();
  if (!_K_factorised)
  {
    Mat A;
    PetscCallAbort(PETSC_COMM_WORLD, MatConvert(K, MATAIJ, MAT_INITIAL_MATRIX, &A));
    if (_near_null_space)
      MatSetNearNullSpace(A, _near_null_space);
    _K_factorised = std::make_unique<la::petsc::Matrix>(A, false);
  }
  else
    PetscCallAbort(PETSC_COMM_WORLD, MatCopy(K, _K_factorised->mat(), SAME_NONZERO_PATTERN));
  _ksp->set_operator(_K_factorised->mat());
  for (int c = 0; c < 2; ++c)
    std::ranges::copy(g[c].array(), _g[c].mutable_array().begin());
  solve_block(_ksp->ksp(), B, X, what);
  _factorised = {t, dt};
}

CavityState HeartBeat::cavity_after(int c, const CavityState& before, const StepInputs& in,
                                    double volume, double pressure, const Outflow& q,
                                    double dt) const
{
  CavityState after = before;
  after.volume = volume;
  after.pressure = pressure;
  if (_prescribed.empty())
  {
    const double P_d = in.distal_pressure[c];
    after.outflow = q.Q;
    after.arterial_pressure = _circulation[c].arterial_pressure(q.Q, P_d, dt);
    after.distal_pressure = _circulation[c].distal_pressure(q.Q, P_d, dt);
    after.phase = next_phase(before.phase, (q.Q > 0) - (q.Q < 0));
  }
  else
  {
    // No valves: the flow is the volume's rate; a change under 0.01 % of
    // the volume in a step counts as isovolumetric.
    after.outflow = (in.volume[c] - volume) / dt;
    const bool moving = std::abs(in.volume[c] - volume) > 1e-4 * before.volume;
    after.phase = next_phase(before.phase, moving ? (after.outflow > 0) - (after.outflow < 0) : 0);
  }
  return after;
}

BeatState HeartBeat::advance(const BeatState& s, double h)
{
  const double t = s.t + h;
  const StepRule rule = _scheme.rule(h, s.previous.dt);
  const StepInputs in = step_inputs(s, rule);
  // From here on the step is backward Euler over dt from the inputs.
  const double dt = rule.effective_dt();
  bind_step(in, t, dt);
  // Newton starts from the motion continued at constant velocity (and the
  // pressure field where it was).
  std::vector<double> u0(s.u.size());
  for (std::size_t i = 0; i < u0.size(); ++i)
    u0[i] = s.u[i] + h * s.v[i];
  _problem->set_solution(u0, s.p);
  if (_factorised and _factorised->dt != dt)
    _factorised.reset();
  la::Vector<double> R = _problem->solution_vector(), x0 = _problem->solution_vector();

  std::array<double, 2> p = {pressure_guess(0, s.cavity[0], t), pressure_guess(1, s.cavity[1], t)};
  std::array<Outflow, 2> q{};
  std::array<double, 2> volume{};
  double R0 = -1, r_last = INFINITY, scale = 1;
  std::vector<double> last_du(R.array().size());
  double last_dp[2] = {0, 0};
  int backtracks = 0;
  for (int it = 0; it <= _newton.max_iterations; ++it)
  {
    _problem->set("lv_pressure", _cavities[0] ? p[0] : 0);
    _problem->set("rv_pressure", _cavities[1] ? p[1] : 0);
    {
      Stopwatch watch(_timings.assembly);
      _problem->residual(R);
    }
    const double r = la::norm(R);
    double G[2] = {0, 0};
    bool balanced = true;
    {
      Stopwatch watch(_timings.coupling);
      const Volumes v = _volumes->measure();
      volume = {v.lv_cavity, v.rv_cavity};
      for (int c = 0; c < 2; ++c)
        if (_cavities[c] and _prescribed.empty())
        {
          q[c] = _circulation[c].outflow(p[c], in.distal_pressure[c], dt);
          G[c] = volume[c] - in.volume[c] + dt * q[c].Q;
          balanced = balanced and std::abs(G[c]) <= 1e-10 * s.cavity[c].volume;
        }
    }
    if (!std::isfinite(r) and backtracks < 8 and it > 0 and it < _newton.max_iterations)
    {
      // Inverted elements: go back half of the last Newton update, and
      // rebuild the Jacobian there.
      ++backtracks;
      scale /= 2;
      auto w = _problem->solution->x()->mutable_array();
      for (std::size_t i = 0; i < w.size(); ++i)
        w[i] -= scale * last_du[i];
      _problem->displacement_changed();
      for (int c = 0; c < 2; ++c)
        p[c] -= scale * last_dp[c];
      _factorised.reset();
      continue;
    }
    if (!std::isfinite(r))
      throw ComputationError(fmt::format("time {:.4f} s: the residual is not finite (inverted "
                                         "elements) after {} Newton iterations",
                                         t, it));
    if (R0 < 0)
      R0 = r;
    if (balanced and (r <= _newton.atol or r <= _newton.rtol * R0))
    {
      BeatState next;
      next.t = t;
      const auto u = _problem->u->x()->array();
      next.u.assign(u.begin(), u.end());
      next.p = _problem->pressure_part(_problem->solution->x()->array());
      {
        Stopwatch watch(_timings.active_law);
        next.active = _law->next(_problem->u);
      }
      for (int c = 0; c < 2; ++c)
        next.cavity[c] = _cavities[c] ? cavity_after(c, s.cavity[c], in, volume[c], p[c], q[c], dt)
                                      : s.cavity[c];
      complete_step(next, s, in, rule);
      next.newton_iterations = it;
      return next;
    }
    if (it == _newton.max_iterations)
      break;
    // A refactorisation costs about seven iterations: worth it only when
    // the stale Jacobian contracts slowly. A beat alone costs the same with
    // a factor 4 (more factorisations, fewer iterations), but with a tangent
    // every step ends on an exact factorisation anyway (for the next step's
    // Newton), and one made within the step is then mostly extra.
    if (!_factorised or r > 0.5 * r_last)
      factorise(t, dt);
    r_last = r;
    {
      Stopwatch watch(_timings.linear_solve);
      auto R_petsc = wrap(R), x0_petsc = wrap(x0);
      solve_checked(_ksp->ksp(), R_petsc.vec(), x0_petsc.vec(),
                    fmt::format("time {:.4f} s, Newton iteration {}", t, it));
      x0.scatter_fwd();
    }
    Stopwatch watch(_timings.coupling);
    // The 2 x 2 Schur system; an absent cavity is an identity row, and so
    // is a prescribed one (p is already P(t)).
    const auto S = pressure_system(q, _g, _x, dt);
    std::array<double, 2> rhs = {0, 0};
    for (int c = 0; c < 2; ++c)
      if (_cavities[c] and _prescribed.empty())
        rhs[c] = -G[c] + la::inner_product(_g[c], x0);
    const std::array<double, 2> dp = solve_2x2(S, rhs);
    auto w = _problem->solution->x()->mutable_array();
    schur_solution(x0, _x, dp, last_du);
    for (std::size_t i = 0; i < w.size(); ++i)
      w[i] += last_du[i];
    _problem->displacement_changed();
    for (int c = 0; c < 2; ++c)
    {
      last_dp[c] = _cavities[c] ? dp[c] : 0;
      p[c] += last_dp[c];
    }
    scale = 1;
  }
  throw ComputationError(fmt::format("time {:.4f} s: Newton did not converge in {} iterations "
                                     "(LV {:.3g} kPa, RV {:.3g} kPa)",
                                     t, _newton.max_iterations, p[0] / kpa, p[1] / kpa));
}

void HeartBeat::schur_solution(const la::Vector<double>& y, const std::vector<la::Vector<double>>& x,
                               const std::array<double, 2>& dp, std::span<double> out) const
{
  const auto Y = y.array();
  for (std::size_t i = 0; i < Y.size(); ++i)
  {
    out[i] = -Y[i];
    for (int c = 0; c < 2; ++c)
      if (_cavities[c])
        out[i] -= x[c].array()[i] * dp[c];
  }
}

BeatState HeartBeat::advance_adaptively(const BeatState& s, double dt, int halvings,
                                        const AfterStep& after_step)
{
  std::optional<BeatState> next;
  try
  {
    next = advance(s, dt);
  }
  catch (const ComputationError& e)
  {
    if (halvings == 0)
      throw;
    spdlog::warn("{}; halving the time step to {:.3g} ms", e.what(), dt / 2 / units::ms);
  }
  if (next)
  {
    if (after_step)
      after_step(s, *next, dt);
    return std::move(*next);
  }
  const BeatState half = advance_adaptively(s, dt / 2, halvings - 1, after_step);
  BeatState end = advance_adaptively(half, dt / 2, halvings - 1, after_step);
  end.newton_iterations += half.newton_iterations;
  return end;
}

void HeartBeat::show(const BeatState& s)
{
  _problem->set_solution(s.u, s.p);
  _law->load(s.active);
  _activation.fill(*_law->activation, s.t);
}

double HeartBeat::mechanical_energy(const BeatState& s) const
{
  auto displacement = std::make_shared<fem::Function<double>>(_problem->space());
  auto velocity = std::make_shared<fem::Function<double>>(_problem->space());
  copy(s.u, *displacement);
  copy(s.v, *velocity);
  return _problem->mechanical_energy(displacement, velocity);
}
} // namespace heart
