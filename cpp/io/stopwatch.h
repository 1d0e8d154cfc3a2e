#pragma once
// Adds the wall time of its scope to a running total.
#include <chrono>

namespace heart
{
class Stopwatch
{
public:
  explicit Stopwatch(double& total) : _total(total), _start(std::chrono::steady_clock::now()) {}
  ~Stopwatch()
  {
    _total += std::chrono::duration<double>(std::chrono::steady_clock::now() - _start).count();
  }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

private:
  double& _total;
  std::chrono::steady_clock::time_point _start;
};
} // namespace heart
