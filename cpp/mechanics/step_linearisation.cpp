#include "mechanics/step_linearisation.h"
#include "mechanics/dof_vectors.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The rows of ActiveLaw::partials: the outputs k_c, tau_c, e_c, sigma_1D.
constexpr int state_variables = 3, fibre_stress_output = 3;

/// Rows of the solution's space, columns of the previous displacement's and
/// velocity's.
FormMatrix input_derivative(const MechanicsProblem& problem, const ufcx_form& form)
{
  return FormMatrix(problem.bind(form, {problem.solution_space(), problem.space()}));
}
} // namespace

StepLinearisation::StepLinearisation(const MechanicsProblem& problem, const ActiveLaw& law)
    : _problem(problem), _law(law),
      _R_u_prev_viscous(input_derivative(problem, *problem.step_forms().du_prev_viscous)),
      _R_u_prev_motion(input_derivative(problem, *problem.step_forms().du_prev_motion)),
      _R_v_prev(input_derivative(problem, *problem.step_forms().dv_prev)),
      _R_sigma(problem.bind(*problem.step_forms().dsigma,
                            {problem.solution_space(), law.kc->function_space()})),
      _fibre_stress_dot(law.kc->function_space()->dofmap()->index_map, 1),
      _fibre_strain_dot(_fibre_stress_dot.map(), 1),
      _u_prev_dot(problem.space()->dofmap()->index_map, 3),
      _v_prev_dot(problem.space()->dofmap()->index_map, 3)
{
  const MaterialPoints& points = *law.points();
  const std::vector<std::int32_t> dofs = points.point_dofs(*law.kc->function_space());
  _inverse_volumes.resize(dofs.size());
  for (std::size_t i = 0; i < dofs.size(); ++i)
    _inverse_volumes[dofs[i]] = 1 / points.volumes()[i];
}

void StepLinearisation::assemble(double dt)
{
  _R_u_prev_viscous.assemble();
  _R_sigma.assemble();
  _partials = _law.partials(_problem.u);
  if (_motion_dt != dt)
  {
    _R_u_prev_motion.assemble();
    _R_v_prev.assemble();
    _motion_dt = dt;
  }
}

std::vector<double> StepLinearisation::through_inputs(int output, const LawInputDirection& d) const
{
  const std::vector<double>* inputs[law_partial_inputs - 1]
      = {&d.state.kc, &d.state.tauc, &d.state.ec, &d.state.ec_rate, &d.sigma0, &d.k0};
  std::vector<double> y(_inverse_volumes.size(), 0.0);
  for (int j = 0; j < law_partial_inputs - 1; ++j)
  {
    const std::vector<double>& partial = _partials[output * law_partial_inputs + 1 + j];
    const std::vector<double>& x = *inputs[j];
    for (std::size_t p = 0; p < y.size(); ++p)
      y[p] += partial[p] * x[p];
  }
  return y;
}

void StepLinearisation::residual_derivative(const std::vector<double>& u_prev_dot,
                                            const std::vector<double>& v_prev_dot,
                                            const LawInputDirection& law_dot, la::Vector<double>& b)
{
  std::copy(u_prev_dot.begin(), u_prev_dot.end(), _u_prev_dot.mutable_array().begin());
  std::copy(v_prev_dot.begin(), v_prev_dot.end(), _v_prev_dot.mutable_array().begin());
  const std::vector<double> sigma_dot = through_inputs(fibre_stress_output, law_dot);
  std::ranges::copy(sigma_dot, _fibre_stress_dot.mutable_array().begin());
  auto u = wrap(_u_prev_dot), v = wrap(_v_prev_dot), sigma = wrap(_fibre_stress_dot), r = wrap(b);
  PetscCallAbort(PETSC_COMM_WORLD, MatMult(_R_u_prev_viscous.mat(), u.vec(), r.vec()));
  PetscCallAbort(PETSC_COMM_WORLD, MatMultAdd(_R_u_prev_motion.mat(), u.vec(), r.vec(), r.vec()));
  PetscCallAbort(PETSC_COMM_WORLD, MatMultAdd(_R_v_prev.mat(), v.vec(), r.vec(), r.vec()));
  PetscCallAbort(PETSC_COMM_WORLD, MatMultAdd(_R_sigma.mat(), sigma.vec(), r.vec(), r.vec()));
  b.scatter_fwd();
  fem::set_bc<double>(b.mutable_array(), _problem.bcs(), 0.0);
}

ActiveState StepLinearisation::state_derivative(la::Vector<double>& u_dot,
                                                const LawInputDirection& law_dot)
{
  // e_1D' = W^-1 dR/dsigma^T u' (forms/mechanics.py).
  auto u = wrap(u_dot), e = wrap(_fibre_strain_dot);
  PetscCallAbort(PETSC_COMM_WORLD, MatMultTranspose(_R_sigma.mat(), u.vec(), e.vec()));
  _fibre_strain_dot.scatter_fwd();
  const auto strain_dot = _fibre_strain_dot.array();
  std::vector<double> d[state_variables];
  for (int k = 0; k < state_variables; ++k)
  {
    d[k] = through_inputs(k, law_dot);
    const std::vector<double>& partial = _partials[k * law_partial_inputs];
    for (std::size_t p = 0; p < d[k].size(); ++p)
      d[k][p] += partial[p] * strain_dot[p] * _inverse_volumes[p];
  }
  return {std::move(d[0]), std::move(d[1]), std::move(d[2]), {}, {}, {}, {}};
}
} // namespace heart
