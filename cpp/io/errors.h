#pragma once
// The two kinds of failure the command line reports without a crash. Both are
// raised on every rank alike (they come from global data or global norms, or
// are made every rank's: io/on_rank_zero).
#include <stdexcept>

namespace heart
{
/// Bad user input (file, key, value); exit code 2.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A computation that cannot go on (a solver that does not converge); exit 1.
class ComputationError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace heart
