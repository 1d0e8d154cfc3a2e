#include "io/on_rank_zero.h"
#include "io/errors.h"

namespace heart
{
namespace
{
enum Outcome : int { done = 0, input_error = 1, computation_error = 2, other_error = 3 };
} // namespace

std::string from_rank_zero(MPI_Comm comm, std::string text)
{
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, comm);
  text.resize(length);
  MPI_Bcast(text.data(), length, MPI_CHAR, 0, comm);
  return text;
}

void on_rank_zero(MPI_Comm comm, const std::function<void()>& work)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  int outcome = done;
  std::string message;
  if (rank == 0)
  {
    try
    {
      work();
    }
    catch (const InputError& e)
    {
      outcome = input_error, message = e.what();
    }
    catch (const ComputationError& e)
    {
      outcome = computation_error, message = e.what();
    }
    catch (const std::exception& e)
    {
      outcome = other_error, message = e.what();
    }
  }
  MPI_Bcast(&outcome, 1, MPI_INT, 0, comm);
  if (outcome == done)
    return;
  message = from_rank_zero(comm, message);
  if (outcome == input_error)
    throw InputError(message);
  if (outcome == computation_error)
    throw ComputationError(message);
  throw std::runtime_error(message);
}
} // namespace heart
