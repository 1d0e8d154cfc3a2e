#include "mechanics/heart_beat.h"
#include "geometry/boundary_tags.h"
#include "geometry/cavity_volumes.h"
#include "geometry/landmarks.h"
#include "mechanics/load_stepping.h"

#include <cavity_volume_p1.h>
#include <cavity_volume_p2.h>
#include <cmath>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <fmt/format.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>

namespace heart
{
using namespace dolfinx;

namespace
{
constexpr double kpa = 1e3, ml = 1e-6, mmhg = 133.322;

CirculationParameters circulation(const Config& c, const std::string& side)
{
  const auto get = [&](const std::string& key) { return c.real("circulation." + side + "_" + key); };
  return {get("rp_mmhg_s_per_ml") * mmhg / ml, get("rc_mmhg_s_per_ml") * mmhg / ml,
          get("c_ml_per_mmhg") * ml / mmhg,    get("psv_kpa") * kpa,
          get("pat_kpa") * kpa,                c.real("circulation.valve_conductance_ml_per_s_per_kpa") * ml / kpa};
}

double global_count(const HeartModel& m, int tag)
{
  double n = m.boundary->find(tag).size();
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_DOUBLE, MPI_SUM, m.mesh->comm());
  return n;
}

double dot(const la::Vector<double>& a, const la::Vector<double>& b)
{
  return la::inner_product(a, b);
}
} // namespace

const char* phase_name(Phase p)
{
  constexpr const char* names[] = {"filling", "isovolumetric_contraction", "ejection",
                                   "isovolumetric_relaxation"};
  return names[int(p)];
}

HeartBeat::HeartBeat(const HeartModel& model, const Config& config)
    : _model(model), _parameters(MechanicsParameters::from_config(config)),
      _newton(NewtonSettings::from_config(config))
{
  _law = std::make_unique<ActiveLaw>(model, ActiveLawParameters::from_config(config));
  // sigma_0 and k_0 per cell, from the segment values.
  const auto segment = model.segment->values();
  const auto& sigma_segments = config.numbers("active.segment_sigma0_kpa");
  auto s0 = _law->sigma0->x()->mutable_array(), k0 = _law->k0->x()->mutable_array();
  const auto& dofmap = *_law->sigma0->function_space()->dofmap();
  for (std::size_t c = 0; c < segment.size(); ++c)
  {
    const double s = (sigma_segments.empty() ? config.real("active.sigma0_kpa")
                                             : sigma_segments.at(segment[c] - 1))
                     * kpa;
    s0[dofmap.cell_dofs(c)[0]] = s;
    k0[dofmap.cell_dofs(c)[0]] = config.real("active.k0_ratio") * s;
  }

  // The dynamic problem reads u_prev and v_prev, which live on its own space.
  auto V = displacement_space(model, _parameters.degree);
  _u_prev = std::make_shared<fem::Function<double>>(V);
  _v_prev = std::make_shared<fem::Function<double>>(V);
  const DynamicTerms dynamic = {_u_prev, _v_prev, _law.get()};
  _problem = std::make_unique<MechanicsProblem>(model, _parameters, &dynamic);
  _problem->set_bcs(base_condition(*_problem, config.string("boundary.base")));

  _cavities = {global_count(model, tags::lv_endocardium) > 0,
               global_count(model, tags::rv_endocardium) > 0};
  _circulation = {Circulation(circulation(config, "lv"), config.real("circulation.lv_par0_kpa") * kpa),
                  Circulation(circulation(config, "rv"), config.real("circulation.rv_par0_kpa") * kpa)};
  _wave = PlaneWave::from_config(config, lowest_point(model, tags::epicardium)[2]);

  // dR/dp and dV/du of each cavity.
  const bool p2 = _parameters.degree == 2;
  const ufcx_form* load[2] = {p2 ? form_mechanics_p2_lv_pressure_load : form_mechanics_p1_lv_pressure_load,
                              p2 ? form_mechanics_p2_rv_pressure_load : form_mechanics_p1_rv_pressure_load};
  const ufcx_form* dvol[2]
      = {p2 ? form_cavity_volume_p2_lv_cavity_derivative : form_cavity_volume_p1_lv_cavity_derivative,
         p2 ? form_cavity_volume_p2_rv_cavity_derivative : form_cavity_volume_p1_rv_cavity_derivative};
  const auto vector = [](const std::array<double, 3>& v)
  { return std::make_shared<const fem::Constant<double>>(std::vector<double>(v.begin(), v.end())); };
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> plane
      = {{"base_point", vector(model.base_point)}, {"base_normal", vector(model.base_normal)}};
  const std::map<fem::IntegralType, const mesh::MeshTags<int>*> facets
      = {{fem::IntegralType::exterior_facet, model.boundary.get()}};
  for (int c = 0; c < 2; ++c)
  {
    _pressure_load[c] = std::make_shared<fem::Form<double>>(
        fem::create_form<double>(*load[c], {V}, {{"u", _problem->u}}, {}, facets));
    _volume_derivative[c] = std::make_shared<fem::Form<double>>(
        fem::create_form<double>(*dvol[c], {V}, {{"u", _problem->u}}, plane, facets));
  }
  _volumes = std::make_unique<CavityVolumes>(model, _problem->u);
  _K = std::make_unique<la::petsc::Matrix>(_problem->create_matrix(), false);
  _ksp = std::make_unique<la::petsc::KrylovSolver>(model.mesh->comm());
  use_direct_solver(_ksp->ksp(), "beat_");
  const char* side[2] = {"lv", "rv"};
  for (int c = 0; c < 2; ++c)
    _state[c].pressure = config.real(fmt::format("circulation.{}_pat_kpa", side[c])) * kpa;
}

int HeartBeat::preload(const Config& config)
{
  // Quasi-static, passive (relaxed muscle), to the atrial pressures.
  MechanicsProblem quasi_static(_model, _parameters);
  quasi_static.set_bcs(base_condition(quasi_static, config.string("boundary.base")));
  NewtonSolver newton(quasi_static, _newton);
  int steps = 0;
  ramp_loads(quasi_static, newton,
             {_cavities[0] ? _state[0].pressure : 0, _cavities[1] ? _state[1].pressure : 0, 0},
             config.integer("load.steps"), config.real("solver.min_step_fraction"),
             [&](const ConvergedStep&) { ++steps; });
  for (auto* f : {_problem->u.get(), _u_prev.get()})
    std::copy(quasi_static.u->x()->array().begin(), quasi_static.u->x()->array().end(),
              f->x()->mutable_array().begin());
  _law->relax(_problem->u);
  const Volumes v = _volumes->measure();
  _state[0].volume = v.lv_cavity;
  _state[1].volume = v.rv_cavity;
  for (int c = 0; c < 2; ++c)
    _state[c].arterial_pressure = _circulation[c].distal_pressure();
  return steps;
}

StepReport HeartBeat::advance(double dt)
{
  const double t = _t + dt;
  _wave.fill(*_law->activation, t);
  _problem->set("dt", dt);
  const auto& V = *_problem->space();
  const auto map = V.dofmap()->index_map;
  la::Vector<double> R(map, 3), x0(map, 3);
  std::vector<la::Vector<double>> b(2, {map, 3}), g(2, {map, 3}), x(2, {map, 3});
  Mat K = _K->mat();
  la::petsc::KrylovSolver& ksp = *_ksp;
  const auto wrap = [](la::Vector<double>& v) { return la::petsc::Vector(la::petsc::create_vector_wrap(v), false); };

  std::array<double, 2> p = {_state[0].pressure, _state[1].pressure};
  std::array<Outflow, 2> q{};
  std::array<double, 2> volume{};
  // Modified Newton: the Jacobian is factorised at the first iteration of a
  // step and again only when the residual falls by less than half.
  double R0 = -1, r_last = 0;
  bool factorised = false;
  std::vector<double> last_du(_problem->u->x()->array().size());
  double last_dp[2] = {0, 0}, scale = 1;
  int backtracks = 0;
  for (int it = 0; it <= _newton.max_iterations; ++it)
  {
    _problem->set("lv_pressure", _cavities[0] ? p[0] : 0);
    _problem->set("rv_pressure", _cavities[1] ? p[1] : 0);
    _problem->residual(R);
    const double r = la::norm(R);
    const Volumes v = _volumes->measure();
    volume = {v.lv_cavity, v.rv_cavity};
    double G[2] = {0, 0};
    bool balanced = true;
    for (int c = 0; c < 2; ++c)
      if (_cavities[c])
      {
        q[c] = _circulation[c].outflow(p[c], dt);
        G[c] = volume[c] - _state[c].volume + dt * q[c].Q;
        balanced = balanced and std::abs(G[c]) <= 1e-10 * _state[c].volume;
      }
    if (!std::isfinite(r) and backtracks < 8 and it > 0)
    {
      // Inverted elements: go back half of the last Newton update.
      ++backtracks;
      scale /= 2;
      auto u = _problem->u->x()->mutable_array();
      for (std::size_t i = 0; i < u.size(); ++i)
        u[i] -= scale * last_du[i];
      for (int c = 0; c < 2; ++c)
        p[c] -= scale * last_dp[c];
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
      // Accept the step.
      _law->advance(_problem->u, dt);
      auto up = _u_prev->x()->mutable_array(), vp = _v_prev->x()->mutable_array();
      const auto u = _problem->u->x()->array();
      for (std::size_t i = 0; i < u.size(); ++i)
      {
        vp[i] = (u[i] - up[i]) / dt;
        up[i] = u[i];
      }
      for (int c = 0; c < 2; ++c)
      {
        CavityState& s = _state[c];
        if (!_cavities[c])
          continue;
        s.arterial_pressure = _circulation[c].arterial_pressure(q[c].Q, dt);
        _circulation[c].advance(q[c].Q, dt);
        s.volume = volume[c];
        s.pressure = p[c];
        s.outflow = q[c].Q;
        if (q[c].Q > 0)
          s.phase = Phase::ejection;
        else if (q[c].Q < 0)
          s.phase = Phase::filling;
        else if (s.phase == Phase::filling)
          s.phase = Phase::isovolumetric_contraction;
        else if (s.phase == Phase::ejection)
          s.phase = Phase::isovolumetric_relaxation;
      }
      _t = t;
      return {t, _state, it};
    }
    if (it == _newton.max_iterations)
      break;
    // With the factorisation, dR/dp and dV/du of that iterate.
    const bool refactor = !factorised or r > 0.5 * r_last;
    r_last = r;
    if (refactor)
    {
      _problem->jacobian(K);
      ksp.set_operator(K);
      factorised = true;
    }
    auto R_petsc = wrap(R), x0_petsc = wrap(x0);
    ksp.solve(x0_petsc.vec(), R_petsc.vec());
    x0.scatter_fwd();
    double S[2][2] = {{1, 0}, {0, 1}}, rhs[2] = {0, 0};
    for (int c = 0; c < 2; ++c)
    {
      if (!_cavities[c] or !refactor)
        continue;
      for (auto [vec, form] : {std::pair{&b[c], _pressure_load[c]}, std::pair{&g[c], _volume_derivative[c]}})
      {
        vec->set(0);
        fem::assemble_vector(vec->mutable_array(), *form);
        vec->scatter_rev(std::plus<double>());
        fem::set_bc<double>(vec->mutable_array(), _problem->bcs(), 0.0);
      }
      auto b_petsc = wrap(b[c]), x_petsc = wrap(x[c]);
      ksp.solve(x_petsc.vec(), b_petsc.vec());
      x[c].scatter_fwd();
    }
    for (int c = 0; c < 2; ++c)
      if (_cavities[c])
      {
        for (int d = 0; d < 2; ++d)
          S[c][d] = (c == d ? dt * q[c].dQ_dP : 0) - (_cavities[d] ? dot(g[c], x[d]) : 0);
        if (!_cavities[1 - c])
          S[c][1 - c] = 0;
        rhs[c] = -G[c] + dot(g[c], x0);
      }
    // The 2 x 2 Schur system (an absent cavity is an identity row).
    const double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    const double dp[2] = {(rhs[0] * S[1][1] - S[0][1] * rhs[1]) / det,
                          (S[0][0] * rhs[1] - S[1][0] * rhs[0]) / det};
    auto u = _problem->u->x()->mutable_array();
    const auto X0 = x0.array();
    for (std::size_t i = 0; i < u.size(); ++i)
    {
      last_du[i] = -X0[i];
      for (int c = 0; c < 2; ++c)
        if (_cavities[c])
          last_du[i] -= x[c].array()[i] * dp[c];
      u[i] += last_du[i];
    }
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
} // namespace heart
