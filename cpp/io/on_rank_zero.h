#pragma once
// Work that one rank does for all (writing images, overlays), whose failure
// must stop every rank alike: the others would otherwise wait for rank 0 in
// the next collective.
#include <functional>
#include <mpi.h>
#include <string>

namespace heart
{
/// Runs `work` on rank 0 and throws what it threw on every rank: an
/// InputError or a ComputationError as such, any other exception as a
/// std::runtime_error, with rank 0's message. Collective.
void on_rank_zero(MPI_Comm comm, const std::function<void()>& work);

/// Rank 0's `text` on every rank. Collective.
std::string from_rank_zero(MPI_Comm comm, std::string text);
} // namespace heart
