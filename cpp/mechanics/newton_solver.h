#pragma once
// Newton's method on a MechanicsProblem: J(u) du = -R(u), u += du, with a
// PETSc linear solver (MUMPS LU, or GMRES + GAMG with the rigid-body
// near-null space for meshes beyond a direct solver's reach).
#include "mechanics/mechanics_problem.h"
#include <dolfinx/la/petsc.h>
#include <memory>

namespace heart
{
/// Makes `ksp` a MUMPS LU solve (options prefixed `prefix` may refine it).
void use_direct_solver(KSP ksp, const std::string& prefix);

/// Makes `ksp` GMRES to the relative residual `rtol` for the Jacobians of
/// `problem` (options prefixed `prefix` may refine it): for a mixed
/// formulation with a Schur-complement
/// block preconditioner, GAMG on the displacement block; otherwise GAMG,
/// whose rigid-body modes it returns, to be set on the operator
/// (MatSetNearNullSpace) and destroyed by the caller (null for a mixed
/// formulation).
MatNullSpace use_iterative_solver(KSP ksp, const MechanicsProblem& problem, const std::string& prefix,
                                  double rtol);

/// Holds the relative tolerance of `ksp` at most `rtol` while it lives (an
/// iterative solver's; a direct solver has none), its other limits as they
/// were.
class TighterTolerance
{
public:
  TighterTolerance(KSP ksp, double rtol);
  ~TighterTolerance();
  TighterTolerance(const TighterTolerance&) = delete;
  TighterTolerance& operator=(const TighterTolerance&) = delete;

private:
  KSP _ksp;
  PetscReal _rtol, _atol, _dtol;
  PetscInt _max_iterations;
};

/// Solves with `ksp` into x for b; a ComputationError saying why (`what`
/// names the system) when PETSc fails or the solver diverges. Collective.
void solve_checked(KSP ksp, Vec b, Vec x, const std::string& what);

struct NewtonSettings
{
  // No defaults here: they are the configuration's (`solver.*`).
  std::string linear;
  double rtol, atol;
  int max_iterations;

  static NewtonSettings from_config(const Config& config);
};

struct NewtonReport
{
  bool converged;
  int iterations;
  double residual;    ///< final residual norm (N)
  std::string reason; ///< why it stopped, when it did not converge
};

class NewtonSolver
{
public:
  NewtonSolver(MechanicsProblem& problem, const NewtonSettings& settings);
  ~NewtonSolver();
  NewtonSolver(const NewtonSolver&) = delete;
  NewtonSolver& operator=(const NewtonSolver&) = delete;

  /// Solves R(solution) = 0 from the current solution (u brought up to
  /// date). On failure it holds the last iterate.
  NewtonReport solve();

private:
  NewtonReport iterate();

  MechanicsProblem& _problem;
  NewtonSettings _settings;
  FormMatrix _A;
  dolfinx::la::petsc::KrylovSolver _ksp;
  MatNullSpace _near_null_space = nullptr;
};
} // namespace heart
