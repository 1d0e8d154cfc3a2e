#pragma once
// The subcommands of `heart`. Each takes the validated configuration and
// writes its results into a ResultDirectory.
#include "io/config.h"
#include <filesystem>
#include <mpi.h>

namespace heart
{
/// `heart mesh`: the generic anatomy, its labels and fibres.
void run_mesh(const Config& config, const std::filesystem::path& out,
              MPI_Comm comm);
} // namespace heart
