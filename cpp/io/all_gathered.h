#pragma once
// Every rank's values concatenated in rank order, on every rank: how the
// plain-data views of a distributed mesh (surface triangles, observed nodes,
// the model as a motion) are made whole.
#include <dolfinx/common/MPI.h>
#include <vector>

namespace heart
{
template <typename T>
std::vector<T> all_gathered(const std::vector<T>& mine, MPI_Comm comm)
{
  const int count = static_cast<int>(mine.size());
  int ranks;
  MPI_Comm_size(comm, &ranks);
  std::vector<int> counts(ranks), offsets(ranks, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int r = 1; r < ranks; ++r)
    offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<T> all(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), count, dolfinx::MPI::mpi_type<T>(), all.data(), counts.data(),
                 offsets.data(), dolfinx::MPI::mpi_type<T>(), comm);
  return all;
}
} // namespace heart
