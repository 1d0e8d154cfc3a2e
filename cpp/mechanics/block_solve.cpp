#include "mechanics/block_solve.h"
#include "io/errors.h"
#include "mechanics/dof_vectors.h"
#include "mechanics/newton_solver.h"

#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <fmt/format.h>
#include <mpi.h>

namespace heart
{
using namespace dolfinx;

void solve_block(KSP ksp, const std::vector<la::Vector<double>>& B,
                 std::vector<la::Vector<double>>& X, const std::string& what)
{
  PC pc;
  KSPGetPC(ksp, &pc);
  PCType type;
  PCGetType(pc, &type);
  if (std::string(type) != PCLU)
  {
    for (std::size_t j = 0; j < B.size(); ++j)
    {
      la::Vector<double> b = B[j];
      auto b_petsc = wrap(b), x_petsc = wrap(X[j]);
      solve_checked(ksp, b_petsc.vec(), x_petsc.vec(), fmt::format("{}, column {}", what, j));
      X[j].scatter_fwd();
    }
    return;
  }
  // Each failure is every rank's: a rank that threw alone would leave the
  // others waiting in the next collective.
  MPI_Comm comm = B.front().map()->comm();
  const auto on_any_rank = [comm](bool here)
  {
    int any = here;
    MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, comm);
    return any != 0;
  };
  if (on_any_rank(KSPSetUp(ksp) != 0))
    throw ComputationError(fmt::format("{}: the factorisation failed in PETSc", what));
  PCFailedReason why;
  PCGetFailedReasonRank(pc, &why);
  if (on_any_rank(why != PC_NOERROR))
    throw ComputationError(fmt::format("{}: the factorisation failed ({})", what,
                                       why != PC_NOERROR ? PCFailedReasons[why] : "on another rank"));
  Mat F;
  PCFactorGetMatrix(pc, &F);

  // Dense blocks of the owned rows, one column per right-hand side.
  const auto& map = *B.front().map();
  const PetscInt n = map.size_local() * B.front().bs(), N = map.size_global() * B.front().bs();
  const PetscInt columns = B.size();
  Mat b, x;
  MatCreateDense(comm, n, PETSC_DECIDE, N, columns, nullptr, &b);
  MatCreateDense(comm, n, PETSC_DECIDE, N, columns, nullptr, &x);
  PetscScalar* values;
  MatDenseGetArrayWrite(b, &values);
  for (PetscInt j = 0; j < columns; ++j)
    std::copy_n(B[j].array().begin(), n, values + j * n);
  MatDenseRestoreArrayWrite(b, &values);
  const bool failed = on_any_rank(MatMatSolve(F, b, x) != 0);
  if (!failed)
  {
    const PetscScalar* solution;
    MatDenseGetArrayRead(x, &solution);
    for (PetscInt j = 0; j < columns; ++j)
    {
      std::copy_n(solution + j * n, n, X[j].mutable_array().begin());
      X[j].scatter_fwd();
    }
    MatDenseRestoreArrayRead(x, &solution);
  }
  MatDestroy(&b);
  MatDestroy(&x);
  if (failed)
    throw ComputationError(fmt::format("{}: the linear solver failed in PETSc", what));
}
} // namespace heart
