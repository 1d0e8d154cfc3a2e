#pragma once
// A function of time over one beat, given by samples and linear between
// them (prescribed cavity pressures, a uniform electrical input).
#include <string>
#include <vector>

namespace heart
{
/// The time within its beat of a step that ends at t > 0: beats are the
/// intervals (k T, (k + 1) T], so the last step of a beat ends at T, not at
/// the start of the next (to round-off in t). t <= 0 is itself.
double time_in_beat(double t, double period);

class TimeSeries
{
public:
  /// Samples (t_k, y_k); the times must increase strictly and cover
  /// [0, period]. Otherwise an InputError that starts with `what`.
  TimeSeries(std::vector<double> t, std::vector<double> y, double period, const std::string& what);

  /// The value at time_in_beat(t).
  double operator()(double t) const;

private:
  std::vector<double> _t, _y;
  double _period;
};
} // namespace heart
