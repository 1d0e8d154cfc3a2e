#pragma once
// The linearisation of a time step in its inputs (forms/mechanics.py, "the
// tangent of a time step"): at the converged step, the derivatives of the
// residual in the previous displacement, the previous velocity and the fibre
// stress of each point, and the active law's partial derivatives at each
// point. The residual's are matrices assembled once per step, so that the
// tangent of every parameter costs matrix-vector products and one solve;
// the law's are pointwise. The law's inputs per material point are, in this
// order, k_c, tau_c, e_c and de_c/dt of the previous step, sigma_0 and k_0.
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
  /// law' (u_prev', v_prev' of the displacement's space, b of the
  /// solution's), zero at the Dirichlet dofs. Collective.
  void residual_derivative(const std::vector<double>& u_prev_dot,
                           const std::vector<double>& v_prev_dot, const LawInputDirection& law_dot,
                           dolfinx::la::Vector<double>& b);

  /// The derivatives of the law's new k_c, tau_c and e_c for the
  /// solution's u_dot (of the solution's space) and the inputs' law_dot
  /// (ghosts included; no rate or fibre stress). Collective.
  ActiveState state_derivative(dolfinx::la::Vector<double>& u_dot, const LawInputDirection& law_dot);

private:
  /// sum_j d(output)/d(input j) law_dot_j at every point: the part of the
  /// output's derivative that does not come through e_1D.
  std::vector<double> through_inputs(int output, const LawInputDirection& law_dot) const;

  const MechanicsProblem& _problem;
  const ActiveLaw& _law;
  /// dR/du_prev is that of the viscous stress plus that of the motion
  /// terms (inertia, dampers), which, like dR/dv_prev, depends on dt alone.
  FormMatrix _R_u_prev_viscous, _R_u_prev_motion, _R_v_prev, _R_sigma;
  std::optional<double> _motion_dt; ///< the dt of the motion terms' matrices
  /// ActiveLaw::partials at the step.
  std::vector<std::vector<double>> _partials;
  /// 1 / the volume of each point, per dof of the law's scalar space.
  std::vector<double> _inverse_volumes;
  /// Per point (dofs of the law's scalar space): sigma_1D' through the
  /// inputs, and e_1D'.
  dolfinx::la::Vector<double> _fibre_stress_dot, _fibre_strain_dot;
  dolfinx::la::Vector<double> _u_prev_dot, _v_prev_dot;
};
} // namespace heart
