#pragma once
// The Bestel-Clement-Sorine active law per material point (forms/mechanics.py,
// bcs_law): its state (active stiffness k_c, active stress tau_c,
// contractile strain e_c and its rate), advanced by one time step from the
// displacement at the end of the step.
#include "geometry/fibres.h"
#include "geometry/heart_model.h"
#include "geometry/material_points.h"
#include "io/config.h"
#include <dolfinx/fem/Constant.h>
#include <dolfinx/fem/Function.h>
#include <map>
#include <vector>

namespace heart
{
struct ActiveLawParameters
{
  double alpha = 1;             ///< -
  double mu = 200;              ///< viscosity of the contractile element, Pa s
  double series_compliance = 0; ///< 1 / E_s (1/Pa); 0: no series element
  double xi0 = 0;               ///< sigma_c = tau_c + mu de_c/dt + k_c xi_0

  static ActiveLawParameters from_config(const Config& config);
};

/// The law's state per material point (dof arrays of the points' scalar
/// space, ghosts included), the fibre stress sigma_1D (Pa) it carries, and
/// the rates of k_c, tau_c and e_c at the step that reached it. As a step's
/// input (StepInputs), k_c, tau_c and e_c are their histories and ec_rate
/// the rate the step freezes.
struct ActiveState
{
  std::vector<double> kc, tauc, ec, ec_rate, stress;
  std::vector<double> kc_rate, tauc_rate;
};

/// sigma_0 (Pa) of each segment 1-18 as configured (active.segment_sigma0_kpa
/// or the uniform active.sigma0_kpa).
std::vector<double> configured_segment_sigma0(const Config& config);

/// sigma_0 and k_0 (Pa) per dof of the law's space as configured: the
/// sigma_0 of each dof's segment (1-18), and k_0 = active.k0_ratio sigma_0.
struct Contractility
{
  std::vector<double> sigma0, k0;
};
Contractility configured_contractility(const Config& config, const std::vector<int>& segment_of_dofs);

/// The law's outputs and the inputs of its partial derivatives (ActiveLaw::partials).
constexpr int law_outputs = 4, law_partial_inputs = 7;

class ActiveLaw
{
public:
  /// The law at the material points of the displacement degree `degree`.
  ActiveLaw(const HeartModel& model, int degree, const ActiveLawParameters& parameters);

  /// Where the law lives, and the fibres there.
  std::shared_ptr<const MaterialPoints> points() const { return _points; }
  const PointFibres& fibres() const { return _fibres; }

  /// Electrical input u (1/s), contractility sigma_0 and k_0 (Pa), per point.
  std::shared_ptr<dolfinx::fem::Function<double>> activation, sigma0, k0;
  /// The state at the start of the step (what the forms read), and its
  /// fibre stress sigma_1D (Pa).
  std::shared_ptr<dolfinx::fem::Function<double>> kc, tauc, ec, ec_rate, stress;

  /// The relaxed state at the displacement u: no active stiffness or stress,
  /// the contractile element at the fibre strain, at rest. (The state of
  /// the muscle before the beat, after a passive preload.)
  ActiveState relaxed(std::shared_ptr<const dolfinx::fem::Function<double>> u) const;

  /// The time step of the law's update (and of the forms that read it).
  void set_time_step(double dt);

  /// k_c, tau_c, e_c and sigma_1D one time step after the current inputs,
  /// for the displacement u (P1 or P2) at the end of the step (the rates are
  /// the time scheme's: complete_step).
  ActiveState next(std::shared_ptr<const dolfinx::fem::Function<double>> u) const;

  /// The law's linearisation at the displacement u: the partial derivative
  /// of output i (k_c, tau_c, e_c, sigma_1D of the step) in input j (e_1D,
  /// then the inputs k_c, tau_c, e_c, de_c/dt of the current state, sigma_0
  /// and k_0) as field i * law_partial_inputs + j, at the dofs of the
  /// points' scalar space.
  std::vector<std::vector<double>> partials(std::shared_ptr<const dolfinx::fem::Function<double>> u) const;

  /// Makes `state` the current one.
  void load(const ActiveState& state);

  /// A field of the law's points (the fibre stress, the electrical input) as
  /// its mean per cell: a DG0 field named `name`, for output.
  std::shared_ptr<dolfinx::fem::Function<double>> per_cell(const dolfinx::fem::Function<double>& field,
                                                           const std::string& name) const;

  /// The law's constants (alpha, mu_active, series_compliance, xi0, dt) by name,
  /// shared with the forms that use sigma_1D, read-only (set_time_step sets dt).
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<double>>> constants() const
  {
    return {_constants.begin(), _constants.end()};
  }

private:
  /// A generated expression of the law, per component, at the dofs of the
  /// points' scalar space.
  std::vector<std::vector<double>>
  evaluate(int which, std::shared_ptr<const dolfinx::fem::Function<double>> u) const;

  const HeartModel& _model;
  std::shared_ptr<const MaterialPoints> _points;
  PointFibres _fibres;
  std::vector<std::int32_t> _dofs; ///< the scalar dof of each point
  std::map<std::string, std::shared_ptr<dolfinx::fem::Constant<double>>> _constants;
};
} // namespace heart
