// Test driver: MPI and PETSc around GoogleTest; only rank 0 reports, every
// rank's failure fails the run.
#include <dolfinx/common/log.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <petscsys.h>

int main(int argc, char* argv[])
{
  MPI_Init(&argc, &argv);
  PetscInitializeNoArguments();
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  ::testing::InitGoogleTest(&argc, argv);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0)
  {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int any = failed;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  PetscFinalize();
  MPI_Finalize();
  return any;
}
