#pragma once
// The discrete quasi-static mechanics problem of forms/mechanics.py on a heart
// model: the displacement, the residual and its Jacobian, and the constants
// (material, loads, springs) that parametrise them.
#include "geometry/fibres.h"
#include "geometry/heart_model.h"
#include "geometry/material_points.h"
#include "io/config.h"
#include "mechanics/form_matrix.h"

#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/Form.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/la/Vector.h>
#include <map>
#include <petscmat.h>
#include <span>
#include <ufcx.h>

namespace heart
{
/// Material, degree, formulation and springs: what fixes the forms.
struct MechanicsParameters
{
  int degree = 1;
  std::string law = "mooney-rivlin";
  /// "displacement", or with a pressure of degree 1 "taylor-hood" (degree 2)
  /// or "p1p1-stabilised" (degree 1).
  std::string formulation = "displacement";
  /// With a pressure: J = 1 exactly instead of the penalty kappa.
  bool incompressible = false;
  /// p1p1-stabilised: beta of the term beta h^2 / mu int grad p . grad q.
  double pressure_stabilisation = 0;
  /// Constants of forms/mechanics.py by name, SI (Pa, Pa/m).
  std::map<std::string, double> constants;

  static MechanicsParameters from_config(const Config& config);
};

class ActiveLaw;

/// The generated forms of a beat's time step that do not depend on the
/// material law (forms/mechanics.py): dR/dp of each cavity pressure, and the
/// residual's derivatives in the step's inputs.
struct StepForms
{
  const ufcx_form *lv_pressure_load, *rv_pressure_load;
  const ufcx_form *du_prev_viscous, *du_prev_motion, *dv_prev, *dsigma;
};

class MechanicsProblem
{
public:
  /// Quasi-static, or with an active law one backward-Euler step of the
  /// beat, whose fibre stress replaces the given active tension.
  MechanicsProblem(const HeartModel& model, const MechanicsParameters& parameters,
                   const ActiveLaw* active_law = nullptr);

  const HeartModel& model() const { return _model; }
  /// The displacement's space.
  std::shared_ptr<const dolfinx::fem::FunctionSpace> space() const { return _V; }
  bool mixed() const { return _W != _V; }

  /// The unknowns Newton solves for: the displacement, or for a mixed
  /// formulation the displacement and the pressure (Pa) in one function.
  std::shared_ptr<dolfinx::fem::Function<double>> solution;
  std::shared_ptr<const dolfinx::fem::FunctionSpace> solution_space() const { return _W; }
  /// The displacement (m): `solution` itself, or for a mixed formulation its
  /// part, copied out by displacement_changed().
  std::shared_ptr<dolfinx::fem::Function<double>> u;
  /// Brings u up to date with `solution` (nothing to do without a pressure).
  void displacement_changed();
  /// Mixed: the entry of `solution` of each of u's (local, unrolled).
  const std::vector<std::int32_t>& displacement_entries() const { return _displacement_entries; }
  /// A vector of the solution's space.
  dolfinx::la::Vector<double> solution_vector() const;
  /// The displacement's and the pressure's dofs (ghosts included) of an
  /// array of the solution's space; the pressure's are empty without one.
  std::vector<double> displacement_part(std::span<const double> w) const;
  std::vector<double> pressure_part(std::span<const double> w) const;
  /// Sets the parts of an array of the solution's space (an empty `p`
  /// leaves the pressure's entries as they are).
  void join(std::span<const double> u, std::span<const double> p, std::span<double> w) const;
  /// Sets the solution, and u, to these parts.
  void set_solution(std::span<const double> u, std::span<const double> p);
  /// A beat's step: the previous displacement and velocity (null when
  /// quasi-static), fields of the displacement's space.
  std::shared_ptr<dolfinx::fem::Function<double>> u_prev, v_prev;
  /// The law-independent forms of the beat's steps in this formulation.
  StepForms step_forms() const;
  /// Active fibre tension per material point (Pa).
  std::shared_ptr<dolfinx::fem::Function<double>> active_tension;

  /// Sets a constant of the forms (e.g. "lv_pressure", Pa).
  void set(const std::string& name, double value);

  void set_bcs(std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>> bcs);
  const std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>>& bcs() const
  {
    return _bcs;
  }

  /// R(solution), with the rows of the Dirichlet dofs set to u - g.
  void residual(dolfinx::la::Vector<double>& b) const;
  /// dR/d(solution), with identity rows and columns at the Dirichlet dofs,
  /// into A (of jacobian_matrix()).
  void jacobian(FormMatrix& A) const;
  /// A generated form of forms/mechanics.py on `spaces` (test, then trial),
  /// bound to the problem's coefficients, constants and facet tags.
  std::shared_ptr<dolfinx::fem::Form<double>>
  bind(const ufcx_form& form,
       const std::vector<std::shared_ptr<const dolfinx::fem::FunctionSpace>>& spaces) const;
  /// A matrix for the Jacobian.
  FormMatrix jacobian_matrix() const { return FormMatrix(_J); }

  /// Stored elastic energy (passive law, penalty, springs) of `displacement`
  /// plus the kinetic energy of `velocity` (J); u is left as it is.
  /// Collective.
  double mechanical_energy(std::shared_ptr<const dolfinx::fem::Function<double>> displacement,
                           std::shared_ptr<const dolfinx::fem::Function<double>> velocity) const;

  /// First Piola-Kirchhoff stress per cell, the mean over its material
  /// points (for verification).
  std::shared_ptr<dolfinx::fem::Function<double>> first_piola_stress() const;

private:
  const HeartModel& _model;
  std::string _law, _variant;
  std::shared_ptr<const dolfinx::fem::FunctionSpace> _V, _W;
  /// Mixed: the displacement's and the pressure's entries of `solution`,
  /// in the order of their collapsed spaces.
  std::vector<std::int32_t> _displacement_entries, _pressure_entries;
  std::shared_ptr<const MaterialPoints> _points;
  PointFibres _fibres;
  std::map<std::string, std::shared_ptr<dolfinx::fem::Constant<double>>> _constants;
  /// The active law's, which the law sets (none in a quasi-static problem).
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<double>>> _law_constants;
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Function<double>>> _coefficients;
  std::shared_ptr<dolfinx::fem::Form<double>> _R, _J;
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>> _bcs;

  /// The forms' constants and the boundary's tags, as create_form takes them.
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<double>>> form_constants() const;
  std::map<dolfinx::fem::IntegralType, const dolfinx::mesh::MeshTags<int>*> form_subdomains() const;
};

/// The displacement space of the mechanics forms of this degree (1 or 2).
std::shared_ptr<dolfinx::fem::FunctionSpace> displacement_space(const HeartModel& model,
                                                                int degree);

/// The Dirichlet conditions on the displacement part of the problem's
/// solution, of [boundary] base: "fixed" (all components),
/// "sliding" (the component along the base normal, which must be z) or
/// "robin" (none: the base springs hold it).
std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>>
base_condition(const MechanicsProblem& problem, const std::string& kind);
} // namespace heart
