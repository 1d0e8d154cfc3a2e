#pragma once
#include <mpi.h>

namespace heart
{
/// Parses the command line and runs the subcommand; returns the exit code
/// (0 success, 1 failure of the computation, 2 bad input).
int run_command_line(int argc, char* argv[], MPI_Comm comm);
} // namespace heart
