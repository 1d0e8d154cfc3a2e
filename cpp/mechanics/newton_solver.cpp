#include "mechanics/newton_solver.h"
#include "io/errors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <dolfinx/common/IndexMap.h>
#include <fmt/format.h>
#include <petscksp.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The six rigid-body modes for GAMG, on `rows` owned rows: row k is the
/// displacement component component[k] of the node at point[k].
MatNullSpace rigid_body_modes(MPI_Comm comm, const std::vector<std::array<double, 3>>& point,
                              const std::vector<int>& component)
{
  const PetscInt rows = point.size();
  std::vector<Vec> modes(6);
  for (Vec& m : modes)
    VecCreateMPI(comm, rows, PETSC_DETERMINE, &m);
  PetscInt first;
  VecGetOwnershipRange(modes[0], &first, nullptr);
  for (PetscInt k = 0; k < rows; ++k)
  {
    const auto& p = point[k];
    const int d = component[k];
    // Translations, then rotations about x, y, z: row j is e_j x p.
    const double rotation[3][3] = {{0, -p[2], p[1]}, {p[2], 0, -p[0]}, {-p[1], p[0], 0}};
    const PetscInt row = first + k;
    for (int j = 0; j < 3; ++j)
    {
      VecSetValue(modes[j], row, j == d ? 1.0 : 0.0, INSERT_VALUES);
      VecSetValue(modes[3 + j], row, rotation[j][d], INSERT_VALUES);
    }
  }
  // PETSc wants an orthonormal basis.
  for (std::size_t k = 0; k < modes.size(); ++k)
  {
    VecAssemblyBegin(modes[k]);
    VecAssemblyEnd(modes[k]);
    for (std::size_t j = 0; j < k; ++j)
    {
      PetscScalar dot;
      VecDot(modes[k], modes[j], &dot);
      VecAXPY(modes[k], -dot, modes[j]);
    }
    VecNormalize(modes[k], nullptr);
  }
  MatNullSpace space;
  MatNullSpaceCreate(comm, PETSC_FALSE, modes.size(), modes.data(), &space);
  for (Vec& m : modes)
    VecDestroy(&m);
  return space;
}

/// The rigid-body modes of a vector space (its owned dofs in order).
MatNullSpace rigid_body_modes(const fem::FunctionSpace& V)
{
  const std::int32_t nodes = V.dofmap()->index_map->size_local();
  const int bs = V.dofmap()->index_map_bs();
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  std::vector<std::array<double, 3>> point;
  std::vector<int> component;
  for (std::int32_t i = 0; i < nodes; ++i)
    for (int d = 0; d < bs; ++d)
    {
      point.push_back({x[3 * i], x[3 * i + 1], x[3 * i + 2]});
      component.push_back(d);
    }
  return rigid_body_modes(V.mesh()->comm(), point, component);
}

/// The preconditioner of GMRES on a mixed formulation's (u, p) system, the
/// upper block-triangular factor of its Schur complement factorisation:
/// GAMG with the rigid-body modes on the displacement block A (without the
/// volumetric stiffness, which the pressure carries, it is an elasticity
/// operator that multigrid handles), and Jacobi on C - B diag(A)^-1 B^T for
/// the pressure.
void use_block_preconditioner(KSP ksp, const MechanicsProblem& problem, const std::string& prefix)
{
  const auto map = problem.solution_space()->dofmap()->index_map; // block size 1
  const std::int32_t owned = map->size_local();
  const std::int64_t first = map->local_range()[0];
  // The displacement's owned entries of the solution, in order (fieldsplit
  // wants them sorted), with the node and component of each.
  const auto& V = *problem.space();
  const std::size_t u_owned = V.dofmap()->index_map->size_local() * 3;
  const std::vector<std::int32_t>& entries = problem.displacement_entries();
  std::vector<std::int32_t> order(u_owned);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::int32_t a, std::int32_t b) { return entries[a] < entries[b]; });
  const std::vector<double> x = V.tabulate_dof_coordinates(false);
  std::vector<PetscInt> u_rows, p_rows;
  std::vector<std::array<double, 3>> point;
  std::vector<int> component;
  // Three components of a node in a row make blocks of 3 for GAMG.
  bool node_blocks = true;
  for (std::size_t k = 0; k < u_owned; ++k)
  {
    const std::int32_t c = order[k];
    u_rows.push_back(first + entries[c]);
    point.push_back({x[3 * (c / 3)], x[3 * (c / 3) + 1], x[3 * (c / 3) + 2]});
    component.push_back(c % 3);
    node_blocks = node_blocks and c % 3 == int(k % 3) and c / 3 == order[k - k % 3] / 3;
  }
  std::vector<char> displacement(owned, 0);
  for (std::size_t i = 0; i < u_owned; ++i)
    displacement[entries[i]] = 1;
  for (std::int32_t i = 0; i < owned; ++i)
    if (!displacement[i])
      p_rows.push_back(first + i);
  MPI_Comm comm = map->comm();
  int blocks = node_blocks;
  MPI_Allreduce(MPI_IN_PLACE, &blocks, 1, MPI_INT, MPI_MIN, comm);
  IS u_is, p_is;
  ISCreateGeneral(comm, u_rows.size(), u_rows.data(), PETSC_COPY_VALUES, &u_is);
  if (blocks)
    ISSetBlockSize(u_is, 3);
  ISCreateGeneral(comm, p_rows.size(), p_rows.data(), PETSC_COPY_VALUES, &p_is);
  MatNullSpace modes = rigid_body_modes(comm, point, component);
  PetscObjectCompose((PetscObject)u_is, "nearnullspace", (PetscObject)modes);
  MatNullSpaceDestroy(&modes);

  PC pc;
  KSPGetPC(ksp, &pc);
  PCSetType(pc, PCFIELDSPLIT);
  PCFieldSplitSetIS(pc, "u", u_is);
  PCFieldSplitSetIS(pc, "p", p_is);
  ISDestroy(&u_is);
  ISDestroy(&p_is);
  PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR);
  // The upper block factor: one displacement solve per application where
  // the full factorisation makes two. GMRES then needs more iterations (59
  // against 56 per solve in the coarse LV's beat; 72-123 against 55-84 in
  // the default heart's inflation) for less time (62 % of it in that beat,
  // 15.4 s against 16.3 in that inflation).
  PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER);
  PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_SELFP, nullptr);
  // The blocks' solvers exist only once the operator is known: they read
  // these options, prefixed to this solver's blocks alone.
  for (auto [key, value] : {std::pair{"fieldsplit_u_ksp_type", "preonly"},
                            {"fieldsplit_u_pc_type", "gamg"},
                            // plain aggregation, as for the displacement formulation
                            {"fieldsplit_u_pc_gamg_agg_nsmooths", "0"},
                            {"fieldsplit_p_ksp_type", "preonly"},
                            {"fieldsplit_p_pc_type", "jacobi"}})
  {
    const std::string option = "-" + prefix + key;
    PetscBool set;
    PetscOptionsHasName(nullptr, nullptr, option.c_str(), &set);
    if (!set) // PETSC_OPTIONS may refine them
      PetscOptionsSetValue(nullptr, option.c_str(), value);
  }
}
} // namespace

MatNullSpace use_iterative_solver(KSP ksp, const MechanicsProblem& problem, const std::string& prefix,
                                  double rtol)
{
  // The prefix first: a mixed formulation's block solvers take it when they
  // are made.
  KSPSetOptionsPrefix(ksp, prefix.c_str());
  KSPSetType(ksp, KSPGMRES);
  KSPGMRESSetRestart(ksp, 100);
  // Preconditioned on the right, so that the tolerance bounds the true
  // residual, not the preconditioner's view of it.
  KSPSetPCSide(ksp, PC_RIGHT);
  KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED);
  KSPSetTolerances(ksp, rtol, PETSC_DEFAULT, PETSC_DEFAULT, 1000);
  MatNullSpace modes = nullptr;
  if (problem.mixed())
    use_block_preconditioner(ksp, problem, prefix);
  else
  {
    PC pc;
    KSPGetPC(ksp, &pc);
    PCSetType(pc, PCGAMG);
    // Smoothed aggregation fails in its eigenvalue estimate on these
    // (non-symmetric) Jacobians; plain aggregation works.
    PCGAMGSetNSmooths(pc, 0);
    modes = rigid_body_modes(*problem.space());
  }
  KSPSetFromOptions(ksp);
  return modes;
}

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

TighterTolerance::TighterTolerance(KSP ksp, double rtol) : _ksp(ksp)
{
  KSPGetTolerances(ksp, &_rtol, &_atol, &_dtol, &_max_iterations);
  KSPSetTolerances(ksp, std::min(rtol, double(_rtol)), _atol, _dtol, _max_iterations);
}

TighterTolerance::~TighterTolerance() { KSPSetTolerances(_ksp, _rtol, _atol, _dtol, _max_iterations); }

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
    : _problem(problem), _settings(settings), _A(problem.jacobian_matrix()),
      _ksp(problem.space()->mesh()->comm())
{
  // Configured on the KSP itself, so that solvers of different kinds do not
  // see each other's settings; only the block preconditioner's inner
  // solvers go through the options database, under this solver's prefix.
  KSP ksp = _ksp.ksp();
  if (settings.linear == "mumps")
    use_direct_solver(ksp, "mechanics_");
  else if ((_near_null_space = use_iterative_solver(ksp, problem, "mechanics_", 1e-10)))
    MatSetNearNullSpace(_A.mat(), _near_null_space);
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
    _problem.jacobian(_A);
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
