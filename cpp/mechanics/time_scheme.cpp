#include "mechanics/time_scheme.h"

#include "io/errors.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace heart
{
std::vector<double> StepRule::history(std::span<const double> y, std::span<const double> y_before,
                                      std::span<const double> rate) const
{
  std::vector<double> r(y.size());
  for (std::size_t i = 0; i < r.size(); ++i)
    r[i] = history(y[i], y_before[i], rate[i]);
  return r;
}

std::vector<double> StepRule::rate(std::span<const double> y_next,
                                   std::span<const double> y_history) const
{
  std::vector<double> r(y_next.size());
  for (std::size_t i = 0; i < r.size(); ++i)
    r[i] = rate(y_next[i], y_history[i]);
  return r;
}

std::vector<double> StepRule::extrapolated_rate(std::span<const double> y,
                                                std::span<const double> y_before,
                                                std::span<const double> rate) const
{
  if (!extrapolates_rates or h_before == 0)
    return {rate.begin(), rate.end()};
  // q(s) = y + f s + c s^2 through y_n-1 at s = -h_before; q'(h) = f + 2 c h.
  std::vector<double> r(y.size());
  for (std::size_t i = 0; i < r.size(); ++i)
  {
    const double c = (y_before[i] - y[i] + rate[i] * h_before) / (h_before * h_before);
    r[i] = rate[i] + 2 * c * h;
  }
  return r;
}

TimeScheme::TimeScheme(const Config& config)
    : TimeScheme(config.string("time.scheme"), config.real("time.rho_inf"))
{
}

TimeScheme::TimeScheme(const std::string& name, double rho_inf) : _name(name), _rho(rho_inf)
{
  if (name != "backward-euler" and name != "two-step")
    throw std::invalid_argument("no time scheme '" + name + "'");
  if (!(rho_inf >= 0 and rho_inf <= 1))
    throw std::invalid_argument("rho_inf must lie in [0, 1]");
}

StepRule TimeScheme::rule(double h, double h_before) const
{
  StepRule r;
  r.h = h;
  r.h_before = h_before;
  if (!second_order())
    return r;
  r.extrapolates_rates = true;
  if (h_before == 0)
  {
    r.beta0 = 1 / (1 + _rho);
  }
  else
  {
    const double omega = h_before / h;
    r.c1 = -(1 - _rho) / (omega * (2 + (1 + _rho) * omega));
    r.c0 = 1 - r.c1;
    r.beta0 = (1 - r.c1 * omega * omega) / 2;
  }
  r.beta1 = _rho * r.beta0;
  return r;
}

int steps_per_beat(const Config& config)
{
  const double period = config.real("time.period_ms"), dt = config.real("time.dt_ms");
  const double steps = std::round(period / dt);
  if (steps < 1 or std::abs(period / dt - steps) > 1e-9 * steps)
    throw InputError(fmt::format("time.period_ms = {} ms is not a whole number of steps of "
                                 "time.dt_ms = {} ms",
                                 period, dt));
  return static_cast<int>(steps);
}
} // namespace heart
