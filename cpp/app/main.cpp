// heart: patient-specific cardiac modelling from the command line.
#include "app/command_line.h"
#include <dolfinx/common/log.h>
#include <petscsys.h>

int main(int argc, char* argv[])
{
  MPI_Init(&argc, &argv);
  PetscInitializeNoArguments(); // the command line is ours, not PETSc's
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  const int code = heart::run_command_line(argc, argv, MPI_COMM_WORLD);
  PetscFinalize();
  MPI_Finalize();
  return code;
}
