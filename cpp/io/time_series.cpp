#include "io/time_series.h"
#include "io/errors.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace heart
{
double time_in_beat(double t, double period)
{
  if (t <= 0)
    return t;
  const double beats_before = std::ceil(t / period - 1e-9) - 1;
  return t - beats_before * period;
}

TimeSeries::TimeSeries(std::vector<double> t, std::vector<double> y, double period,
                       const std::string& what)
    : _t(std::move(t)), _y(std::move(y)), _period(period)
{
  for (std::size_t k = 1; k < _t.size(); ++k)
    if (!(_t[k] > _t[k - 1]))
      throw InputError(fmt::format("{}: the times must increase, but row {} has t = {} after {}",
                                   what, k + 1, _t[k], _t[k - 1]));
  // A relative slack for times written with few digits.
  const double slack = 1e-9 * period;
  if (_t.empty() or _t.front() > slack or _t.back() < period - slack)
    throw InputError(fmt::format("{}: the samples must cover the beat [0, {}] s, they cover [{}, {}] s",
                                 what, period, _t.empty() ? NAN : _t.front(),
                                 _t.empty() ? NAN : _t.back()));
}

double TimeSeries::operator()(double t) const
{
  const double s = time_in_beat(t, _period);
  const auto k = std::upper_bound(_t.begin(), _t.end(), s) - _t.begin();
  if (k == 0)
    return _y.front();
  if (k == std::ptrdiff_t(_t.size()))
    return _y.back();
  const double w = (s - _t[k - 1]) / (_t[k] - _t[k - 1]);
  return (1 - w) * _y[k - 1] + w * _y[k];
}
} // namespace heart
