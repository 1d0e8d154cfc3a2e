#pragma once
// The linearisation of a time step in its inputs (forms/mechanics.py, "the
// tangent of a time step"): at the converged step, the derivatives of the
// residual in the previous displacement, the previous velocity and the fibre
// stress of each point, those of the fibre stress in the active law's inputs,
// and those of the law's new state in the displacement and in the law's
// inputs. Each is a matrix assembled once per step, so that
// the tangent of every parameter costs matrix-vector products and one
// solve. The law's inputs per material point are, in this order, k_c, tau_c,
// e_c and de_c/dt of the previous step, sigma_0 and k_0.
#include "mechanics/active_law.h"
#include "mechanics/mechanics_problem.h"

#include <dolfinx/la/petsc.h>
#include <optional>

namespace heart
{
/// The derivative of the law's inputs in a parameter: the previous state's
/// and those of sigma_0 and k_0 (dofs of the law's space, ghosts
/// included).
struct LawInputDirection
{
  const ActiveState& state;
  const std::vector<double>& sigma0;
  const std::vector<double>& k0;
};

class StepLinearisation
{
public:
  /// For the time steps of `problem` (a beat's: it reads u_prev, v_prev and
  /// `law`).
  StepLinearisation(const MechanicsProblem& problem, const ActiveLaw& law);

  /// Assembles the derivatives at the problem's current displacement and
  /// inputs. Collective.
  void assemble(double dt);

  /// b = dR/du_prev u_prev' + dR/dv_prev v_prev' + dR/dsigma dsigma/dlaw
  /// law', zero at the Dirichlet dofs. Collective.
  void residual_derivative(const std::vector<double>& u_prev_dot,
                           const std::vector<double>& v_prev_dot, const LawInputDirection& law_dot,
                           dolfinx::la::Vector<double>& b);

  /// The derivatives of the law's new k_c, tau_c and e_c for the
  /// displacement's u_dot and the inputs' law_dot (ghosts included; no
  /// rate or fibre stress). Collective.
  ActiveState state_derivative(dolfinx::la::Vector<double>& u_dot, const LawInputDirection& law_dot);

private:
  /// law_dot into the blocked layout of the law-input space.
  dolfinx::la::Vector<double>& pack(const LawInputDirection& law_dot);
  static void assemble_into(dolfinx::la::petsc::Matrix& A, const dolfinx::fem::Form<double>& a);

  const MechanicsProblem& _problem;
  /// The law's scalar space (one value per point), its inputs' and its
  /// state's.
  std::shared_ptr<const dolfinx::fem::FunctionSpace> _points, _inputs, _state;
  std::shared_ptr<dolfinx::fem::Form<double>> _dR_du_prev, _dR_dv_prev, _dR_dsigma, _dsigma_dlaw,
      _dstate_du, _dstate_dlaw;
  std::unique_ptr<dolfinx::la::petsc::Matrix> _R_u_prev, _R_v_prev, _R_sigma, _sigma_law,
      _state_u, _state_law;
  std::optional<double> _v_prev_dt; ///< dR/dv_prev is -rho M / dt: kept while dt is
  /// The law's space's dof of each material point, and the block of that
  /// point in the input and state spaces.
  std::vector<std::int32_t> _scalar_dof, _input_block, _state_block;
  /// 1 / the volume of each point, per dof of the state space and of the
  /// scalar space: the pointwise derivatives' rows are integrals over the
  /// points.
  dolfinx::la::Vector<double> _inverse_volumes, _inverse_point_volumes;
  dolfinx::la::Vector<double> _law_dot, _fibre_stress_dot, _state_dot, _u_prev_dot, _v_prev_dot;
};
} // namespace heart
