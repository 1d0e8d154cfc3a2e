#pragma once
// The discrete quasi-static mechanics problem of forms/mechanics.py on a heart
// model: the displacement, the residual and its Jacobian, and the constants
// (material, loads, springs) that parametrise them.
#include "geometry/fibres.h"
#include "geometry/heart_model.h"
#include "geometry/material_points.h"
#include "io/config.h"

#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/Form.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/la/Vector.h>
#include <map>
#include <petscmat.h>
#include <ufcx.h>

namespace heart
{
/// Material, degree and springs: what fixes the forms.
struct MechanicsParameters
{
  int degree = 1;
  std::string law = "mooney-rivlin";
  /// Constants of forms/mechanics.py by name, SI (Pa, Pa/m).
  std::map<std::string, double> constants;

  static MechanicsParameters from_config(const Config& config);
};

class ActiveLaw;

/// What turns the quasi-static problem into a time step of the beat: the
/// previous displacement and velocity, and the active law whose fibre stress
/// replaces the given active tension.
struct DynamicTerms
{
  std::shared_ptr<const dolfinx::fem::Function<double>> u_prev, v_prev;
  const ActiveLaw* active_law;
};

class MechanicsProblem
{
public:
  /// Quasi-static (no `dynamic`) or one backward-Euler step of the beat.
  MechanicsProblem(const HeartModel& model, const MechanicsParameters& parameters,
                   const DynamicTerms* dynamic = nullptr);

  const HeartModel& model() const { return _model; }
  std::shared_ptr<const dolfinx::fem::FunctionSpace> space() const { return _V; }
  int degree() const { return _degree; }

  /// The unknown displacement (m).
  std::shared_ptr<dolfinx::fem::Function<double>> u;
  /// Active fibre tension per material point (Pa).
  std::shared_ptr<dolfinx::fem::Function<double>> active_tension;

  /// Where the stress is integrated, and the fibres there.
  const MaterialPoints& points() const { return *_points; }

  /// Sets a constant of the forms (e.g. "lv_pressure", Pa).
  void set(const std::string& name, double value);
  double get(const std::string& name) const;

  void set_bcs(std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>> bcs);
  const std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>>& bcs() const
  {
    return _bcs;
  }

  /// R(u), with the rows of the Dirichlet dofs set to u - g.
  void residual(dolfinx::la::Vector<double>& b) const;
  /// dR/du, with identity rows and columns at the Dirichlet dofs.
  void jacobian(Mat A) const;
  /// A generated form of forms/mechanics.py on `spaces` (test, then trial),
  /// bound to the problem's coefficients, constants and facet tags.
  std::shared_ptr<dolfinx::fem::Form<double>>
  bind(const ufcx_form& form,
       const std::vector<std::shared_ptr<const dolfinx::fem::FunctionSpace>>& spaces) const;
  /// A matrix for the Jacobian: "baij" (3 x 3 blocks, the fastest to
  /// assemble and factorise) or "aij" (what GAMG in PETSc 3.18 needs).
  Mat create_matrix(const std::string& type) const;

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
  int _degree;
  std::string _law;
  std::shared_ptr<dolfinx::fem::FunctionSpace> _V;
  std::shared_ptr<const MaterialPoints> _points;
  PointFibres _fibres;
  std::map<std::string, std::shared_ptr<dolfinx::fem::Constant<double>>> _constants;
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Function<double>>> _coefficients;
  std::shared_ptr<dolfinx::fem::Form<double>> _R, _J;
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>> _bcs;
};

/// The displacement space of the mechanics forms of this degree (1 or 2).
std::shared_ptr<dolfinx::fem::FunctionSpace> displacement_space(const HeartModel& model,
                                                                int degree);

/// The Dirichlet conditions of [boundary] base: "fixed" (all components),
/// "sliding" (the component along the base normal, which must be z) or
/// "robin" (none: the base springs hold it).
std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>>
base_condition(const MechanicsProblem& problem, const std::string& kind);
} // namespace heart
