#include "mechanics/step_linearisation.h"
#include "mechanics/dof_vectors.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>

namespace heart
{
using namespace dolfinx;

namespace
{
constexpr int law_inputs = 6, state_variables = 3;
} // namespace

StepLinearisation::StepLinearisation(const MechanicsProblem& problem, const ActiveLaw& law)
    : _problem(problem), _points(law.kc->function_space()),
      _inputs(law.points()->space(law_inputs)), _state(law.points()->space(state_variables)),
      _inverse_volumes(_state->dofmap()->index_map, state_variables),
      _inverse_point_volumes(_points->dofmap()->index_map, 1),
      _law_dot(_inputs->dofmap()->index_map, law_inputs),
      _fibre_stress_dot(_points->dofmap()->index_map, 1),
      _state_dot(_state->dofmap()->index_map, state_variables),
      _u_prev_dot(problem.space()->dofmap()->index_map, 3),
      _v_prev_dot(problem.space()->dofmap()->index_map, 3)
{
  const bool p2 = problem.degree() == 2;
  auto V = problem.space();
  _dR_du_prev = problem.bind(p2 ? *form_mechanics_p2_Rdyn_du_prev : *form_mechanics_p1_Rdyn_du_prev,
                             {V, V});
  _dR_dv_prev = problem.bind(p2 ? *form_mechanics_p2_Rdyn_dv_prev : *form_mechanics_p1_Rdyn_dv_prev,
                             {V, V});
  _dR_dsigma = problem.bind(p2 ? *form_mechanics_p2_Rdyn_dsigma : *form_mechanics_p1_Rdyn_dsigma,
                            {V, _points});
  _dsigma_dlaw = problem.bind(
      p2 ? *form_mechanics_p2_fibre_stress_dlaw : *form_mechanics_p1_fibre_stress_dlaw,
      {_points, _inputs});
  _dstate_du = problem.bind(p2 ? *form_mechanics_p2_law_state_du : *form_mechanics_p1_law_state_du,
                            {_state, V});
  _dstate_dlaw = problem.bind(
      p2 ? *form_mechanics_p2_law_state_dlaw : *form_mechanics_p1_law_state_dlaw, {_state, _inputs});
  // 3 x 3 blocks (twice as fast to assemble) where rows and columns are
  // displacements.
  for (auto [A, a, type] : {std::tuple{&_R_u_prev, _dR_du_prev, "baij"},
                            std::tuple{&_R_v_prev, _dR_dv_prev, "baij"},
                            std::tuple{&_R_sigma, _dR_dsigma, "aij"},
                            std::tuple{&_sigma_law, _dsigma_dlaw, "aij"},
                            std::tuple{&_state_u, _dstate_du, "aij"},
                            std::tuple{&_state_law, _dstate_dlaw, "aij"}})
    *A = std::make_unique<la::petsc::Matrix>(fem::petsc::create_matrix(*a, type), false);
  const MaterialPoints& points = *law.points();
  _scalar_dof = points.point_dofs(*law.kc->function_space());
  _input_block = points.point_dofs(*_inputs);
  _state_block = points.point_dofs(*_state);
  auto x = _inverse_volumes.mutable_array();
  auto y = _inverse_point_volumes.mutable_array();
  for (std::size_t i = 0; i < _state_block.size(); ++i)
  {
    for (int k = 0; k < state_variables; ++k)
      x[state_variables * _state_block[i] + k] = 1 / points.volumes()[i];
    y[_scalar_dof[i]] = 1 / points.volumes()[i];
  }
}

void StepLinearisation::assemble_into(la::petsc::Matrix& A, const fem::Form<double>& a)
{
  Mat M = A.mat();
  MatZeroEntries(M);
  fem::assemble_matrix(la::petsc::Matrix::set_block_fn(M, ADD_VALUES), a, {});
  MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY);
}

void StepLinearisation::assemble(double dt)
{
  for (auto [A, a] : {std::pair{&_R_u_prev, _dR_du_prev}, std::pair{&_R_sigma, _dR_dsigma},
                      std::pair{&_sigma_law, _dsigma_dlaw}, std::pair{&_state_u, _dstate_du},
                      std::pair{&_state_law, _dstate_dlaw}})
    assemble_into(**A, *a);
  for (auto* A : {&_state_u, &_state_law})
    MatDiagonalScale((*A)->mat(), wrap(_inverse_volumes).vec(), nullptr);
  MatDiagonalScale(_sigma_law->mat(), wrap(_inverse_point_volumes).vec(), nullptr);
  if (_v_prev_dt != dt)
  {
    assemble_into(*_R_v_prev, *_dR_dv_prev);
    _v_prev_dt = dt;
  }
}

la::Vector<double>& StepLinearisation::pack(const LawInputDirection& d)
{
  const std::vector<double>* inputs[law_inputs]
      = {&d.state.kc, &d.state.tauc, &d.state.ec, &d.state.ec_rate, &d.sigma0, &d.k0};
  auto x = _law_dot.mutable_array();
  for (std::size_t p = 0; p < _scalar_dof.size(); ++p)
    for (int i = 0; i < law_inputs; ++i)
      x[law_inputs * _input_block[p] + i] = (*inputs[i])[_scalar_dof[p]];
  return _law_dot;
}

void StepLinearisation::residual_derivative(const std::vector<double>& u_prev_dot,
                                            const std::vector<double>& v_prev_dot,
                                            const LawInputDirection& law_dot, la::Vector<double>& b)
{
  std::copy(u_prev_dot.begin(), u_prev_dot.end(), _u_prev_dot.mutable_array().begin());
  std::copy(v_prev_dot.begin(), v_prev_dot.end(), _v_prev_dot.mutable_array().begin());
  auto u = wrap(_u_prev_dot), v = wrap(_v_prev_dot), law = wrap(pack(law_dot)), r = wrap(b);
  auto sigma = wrap(_fibre_stress_dot);
  MatMult(_sigma_law->mat(), law.vec(), sigma.vec());
  MatMult(_R_u_prev->mat(), u.vec(), r.vec());
  MatMultAdd(_R_v_prev->mat(), v.vec(), r.vec(), r.vec());
  MatMultAdd(_R_sigma->mat(), sigma.vec(), r.vec(), r.vec());
  b.scatter_fwd();
  fem::set_bc<double>(b.mutable_array(), _problem.bcs(), 0.0);
}

ActiveState StepLinearisation::state_derivative(la::Vector<double>& u_dot,
                                                const LawInputDirection& law_dot)
{
  auto u = wrap(u_dot), law = wrap(pack(law_dot)), s = wrap(_state_dot);
  MatMult(_state_u->mat(), u.vec(), s.vec());
  MatMultAdd(_state_law->mat(), law.vec(), s.vec(), s.vec());
  _state_dot.scatter_fwd();
  auto v = split_components(_state_dot.array(), state_variables, _scalar_dof, _state_block);
  return {std::move(v[0]), std::move(v[1]), std::move(v[2]), {}, {}};
}
} // namespace heart
