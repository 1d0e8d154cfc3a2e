#include "mechanics/newton_solver.h"
#include "io/errors.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <fmt/format.h>
#include <petscksp.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The six rigid-body modes of a vector P1/P2 space, for GAMG.
MatNullSpace rigid_body_modes(const fem::FunctionSpace& V)
{
  const auto map = V.dofmap()->index_map;
  const int bs = V.dofmap()->index_map_bs();
  const std::int32_t n = map->size_local();
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  std::vector<la::Vector<double>> modes;
  for (int k = 0; k < 6; ++k)
    modes.emplace_back(map, bs);
  for (std::int32_t i = 0; i < n; ++i)
  {
    const double* p = &x[3 * i];
    for (int d = 0; d < 3; ++d)
      modes[d].mutable_array()[bs * i + d] = 1;
    // Rotations about x, y, z.
    modes[3].mutable_array()[bs * i + 1] = -p[2];
    modes[3].mutable_array()[bs * i + 2] = p[1];
    modes[4].mutable_array()[bs * i + 0] = p[2];
    modes[4].mutable_array()[bs * i + 2] = -p[0];
    modes[5].mutable_array()[bs * i + 0] = -p[1];
    modes[5].mutable_array()[bs * i + 1] = p[0];
  }
  // PETSc wants an orthonormal basis.
  std::vector<Vec> vecs;
  for (auto& m : modes)
    vecs.push_back(la::petsc::create_vector_wrap(m));
  for (std::size_t k = 0; k < vecs.size(); ++k)
  {
    for (std::size_t j = 0; j < k; ++j)
    {
      PetscScalar d;
      VecDot(vecs[k], vecs[j], &d);
      VecAXPY(vecs[k], -d, vecs[j]);
    }
    VecNormalize(vecs[k], nullptr);
  }
  MatNullSpace space;
  MatNullSpaceCreate(map->comm(), PETSC_FALSE, vecs.size(), vecs.data(), &space);
  for (Vec& v : vecs)
    VecDestroy(&v);
  return space;
}
} // namespace

void use_direct_solver(KSP ksp, const std::string& prefix)
{
  PC pc;
  KSPGetPC(ksp, &pc);
  KSPSetType(ksp, KSPPREONLY);
  PCSetType(pc, PCLU);
  PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
  // Options with this prefix (PETSC_OPTIONS) may refine the settings.
  KSPSetOptionsPrefix(ksp, prefix.c_str());
  KSPSetFromOptions(ksp);
}

void solve_checked(KSP ksp, Vec b, Vec x, const std::string& what)
{
  if (KSPSolve(ksp, b, x) != 0)
    throw ComputationError(fmt::format("{}: the linear solver failed in PETSc", what));
  KSPConvergedReason why;
  KSPGetConvergedReason(ksp, &why);
  PetscInt iterations;
  KSPGetIterationNumber(ksp, &iterations);
  if (why < 0)
    throw ComputationError(fmt::format("{}: the linear solver failed ({} after {} iterations)",
                                       what, KSPConvergedReasons[why], iterations));
}

NewtonSettings NewtonSettings::from_config(const Config& c)
{
  return {c.string("solver.linear"), c.real("solver.rtol"), c.real("solver.atol"),
          int(c.integer("solver.max_iterations"))};
}

NewtonSolver::NewtonSolver(MechanicsProblem& problem, const NewtonSettings& settings)
    : _problem(problem), _settings(settings), _A(problem.create_matrix(settings.linear == "mumps" ? "baij" : "aij"), false),
      _ksp(problem.space()->mesh()->comm())
{
  if (settings.linear != "mumps" and problem.mixed())
    throw InputError(fmt::format("solver.linear = \"{}\" solves the displacement formulation "
                                 "only: use \"mumps\" with mechanics.formulation = "
                                 "\"taylor-hood\"",
                                 settings.linear));
  // Configured on the KSP itself, not in PETSc's global options database, so
  // that solvers of different kinds do not see each other's settings.
  KSP ksp = _ksp.ksp();
  if (settings.linear == "mumps")
    use_direct_solver(ksp, "mechanics_");
  else
  {
    KSPSetType(ksp, KSPGMRES);
    KSPGMRESSetRestart(ksp, 100);
    KSPSetTolerances(ksp, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 1000);
    PC pc;
    KSPGetPC(ksp, &pc);
    PCSetType(pc, PCGAMG);
    // Smoothed aggregation fails in its eigenvalue estimate on these
    // (non-symmetric) Jacobians; plain aggregation works.
    PCGAMGSetNSmooths(pc, 0);
    _near_null_space = rigid_body_modes(*problem.space());
    MatSetNearNullSpace(_A.mat(), _near_null_space);
    KSPSetOptionsPrefix(ksp, "mechanics_");
    KSPSetFromOptions(ksp);
  }
}

NewtonSolver::~NewtonSolver()
{
  if (_near_null_space)
    MatNullSpaceDestroy(&_near_null_space);
}

NewtonReport NewtonSolver::solve()
{
  const NewtonReport report = iterate();
  _problem.displacement_changed();
  return report;
}

NewtonReport NewtonSolver::iterate()
{
  const auto& V = *_problem.solution_space();
  la::Vector<double> b(V.dofmap()->index_map, V.dofmap()->index_map_bs());
  la::Vector<double> du(V.dofmap()->index_map, V.dofmap()->index_map_bs());
  la::petsc::Vector b_petsc(la::petsc::create_vector_wrap(b), false);
  la::petsc::Vector du_petsc(la::petsc::create_vector_wrap(du), false);
  auto u = _problem.solution->x()->mutable_array();

  _problem.residual(b);
  double r0 = la::norm(b), r = r0;
  for (int it = 0; it <= _settings.max_iterations; ++it)
  {
    if (!std::isfinite(r))
      return {false, it, r, "the residual is not finite (inverted elements)"};
    if (r <= _settings.atol or r <= _settings.rtol * r0)
      return {true, it, r, ""};
    if (it == _settings.max_iterations)
      break;
    _problem.jacobian(_A.mat());
    _ksp.set_operator(_A.mat());
    // J du = R, then u -= du (R already holds u - g at Dirichlet rows).
    try
    {
      solve_checked(_ksp.ksp(), b_petsc.vec(), du_petsc.vec(), "Newton");
    }
    catch (const ComputationError& e)
    {
      return {false, it, r, e.what()};
    }
    du.scatter_fwd();
    const auto d = du.array();
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] -= d[i];
    _problem.residual(b);
    r = la::norm(b);
  }
  return {false, _settings.max_iterations, r,
          fmt::format("no convergence in {} iterations", _settings.max_iterations)};
}
} // namespace heart
