// The beat's time scheme on ordinary differential equations with closed-form
// solutions: exactness, order, damping at infinite stiffness, energy.
#include "mechanics/time_scheme.h"

#include <array>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
using Vec2 = std::array<double, 2>;
using Mat2 = std::array<Vec2, 2>;

/// y' = A y + g(t) from y(0) by the scheme's steps h_k, as the beat uses it:
/// y_n+1 = y^ + dt (A y_n+1 + g(t_n+1)) with the rule's history and dt.
/// Returns y at the end.
Vec2 integrate(const TimeScheme& scheme, const Mat2& A, const std::function<Vec2(double)>& g, Vec2 y,
               const std::vector<double>& steps)
{
  const auto f = [&](const Vec2& x, double t)
  {
    const Vec2 gt = g(t);
    return Vec2{A[0][0] * x[0] + A[0][1] * x[1] + gt[0], A[1][0] * x[0] + A[1][1] * x[1] + gt[1]};
  };
  double t = 0, h_before = 0;
  Vec2 rate = f(y, 0), before = y;
  for (double h : steps)
  {
    const StepRule rule = scheme.rule(h, h_before);
    const double dt = rule.effective_dt();
    Vec2 b;
    const Vec2 gt = g(t + h);
    for (int i = 0; i < 2; ++i)
      b[i] = rule.history(y[i], before[i], rate[i]) + dt * gt[i];
    // (I - dt A) y_n+1 = b.
    const double m00 = 1 - dt * A[0][0], m01 = -dt * A[0][1], m10 = -dt * A[1][0],
                 m11 = 1 - dt * A[1][1], det = m00 * m11 - m01 * m10;
    const Vec2 next = {(b[0] * m11 - m01 * b[1]) / det, (m00 * b[1] - m10 * b[0]) / det};
    for (int i = 0; i < 2; ++i)
      rate[i] = rule.rate(next[i], b[i] - dt * gt[i]);
    before = y;
    y = next;
    t += h;
    h_before = h;
  }
  return y;
}

/// Steps over [0, T]: n pairs of h and h/2 with 3 n h / 2 = T (the rule's
/// step ratio changes at every step).
std::vector<double> uneven_steps(double T, int n)
{
  const double h = T / (1.5 * n);
  std::vector<double> steps;
  for (int k = 0; k < n; ++k)
    steps.insert(steps.end(), {h, h / 2});
  return steps;
}
} // namespace

// y' = 2 - 10 t, y = 3 + 2 t - 5 t^2: exact to round-off for every rho_inf
// and uneven steps, the first step's theta-method aside (it starts from the
// exact y and rate at the first step's end).
TEST(TimeScheme, TwoStepRuleIsExactForQuadraticsOnUnevenSteps)
{
  const auto y = [](double t) { return 3 + 2 * t - 5 * t * t; };
  const auto f = [](double t) { return 2 - 10 * t; };
  for (double rho : {0.0, 0.3, 1.0})
  {
    const TimeScheme scheme("two-step", rho);
    double t = 0.1, h_before = 0.07;
    for (double h : {0.05, 0.02, 0.08, 0.03})
    {
      const StepRule rule = scheme.rule(h, h_before);
      const double history = rule.history(y(t), y(t - h_before), f(t));
      EXPECT_NEAR(history + rule.effective_dt() * f(t + h), y(t + h), 1e-14) << rho << " " << h;
      EXPECT_NEAR(rule.rate(y(t + h), history), f(t + h), 1e-11) << rho << " " << h;
      // The frozen rate, extrapolated: the quadratic's rate at the end.
      const std::vector<double> now = {y(t)}, before = {y(t - h_before)}, rate = {f(t)};
      EXPECT_NEAR(rule.extrapolated_rate(now, before, rate)[0], f(t + h), 1e-11);
      t += h;
      h_before = h;
    }
  }
}

// y' = -y + cos t, y(0) = 1: y = (cos t + sin t) / 2 + exp(-t) / 2. The error
// at t = 2 falls 4 times per halving of the steps for every rho_inf, twice
// for backward Euler.
TEST(TimeScheme, ErrorFallsAtSecondOrderAndAtFirstForBackwardEuler)
{
  const Mat2 A = {Vec2{-1, 0}, Vec2{0, -1}};
  const auto g = [](double t) { return Vec2{std::cos(t), 0}; };
  const double T = 2, exact = (std::cos(T) + std::sin(T)) / 2 + std::exp(-T) / 2;
  const std::vector<std::pair<TimeScheme, double>> cases
      = {{TimeScheme("two-step", 0.0), 4}, {TimeScheme("two-step", 0.5), 4},
         {TimeScheme("two-step", 1.0), 4}, {TimeScheme("backward-euler", 0), 2}};
  for (const auto& [scheme, ratio] : cases)
  {
    double error[2];
    for (int k = 0; k < 2; ++k)
      error[k] = integrate(scheme, A, g, {1, 0}, uneven_steps(T, 80 << k))[0] - exact;
    EXPECT_NEAR(error[0] / error[1], ratio, 0.1 * ratio) << scheme.name();
  }
}

// y' = lambda y with lambda h = -1e8: each step multiplies y by -rho_inf
// (after the first, the theta-method's, which multiplies it by -rho_inf too).
TEST(TimeScheme, StiffComponentsAreDampedByRhoInfPerStep)
{
  const Mat2 A = {Vec2{-1e8, 0}, Vec2{0, -1e8}};
  const auto none = [](double) { return Vec2{0, 0}; };
  for (double rho : {0.0, 0.5, 1.0})
  {
    const TimeScheme scheme("two-step", rho);
    const Vec2 y5 = integrate(scheme, A, none, {1, 0}, std::vector<double>(5, 1.0));
    const Vec2 y6 = integrate(scheme, A, none, {1, 0}, std::vector<double>(6, 1.0));
    if (rho == 0)
      EXPECT_LT(std::abs(y6[0]), 1e-7);
    else
      EXPECT_NEAR(y6[0] / y5[0], -rho, 1e-6 * rho) << rho;
  }
}

// The oscillator u' = v, v' = -u keeps u^2 + v^2 at rho_inf = 1 (the
// trapezoidal rule) to round-off over 1000 steps, on uneven steps too;
// rho_inf < 1 loses some.
TEST(TimeScheme, TrapezoidalRuleConservesTheOscillatorsEnergy)
{
  const Mat2 A = {Vec2{0, 1}, Vec2{-1, 0}};
  const auto none = [](double) { return Vec2{0, 0}; };
  const Vec2 conserved = integrate(TimeScheme("two-step", 1.0), A, none, {1, 0}, uneven_steps(50, 500));
  EXPECT_NEAR(conserved[0] * conserved[0] + conserved[1] * conserved[1], 1, 1e-12);
  const Vec2 damped = integrate(TimeScheme("two-step", 0.5), A, none, {1, 0}, uneven_steps(50, 500));
  EXPECT_LT(damped[0] * damped[0] + damped[1] * damped[1], 0.999);
}

TEST(TimeScheme, UnknownNamesAndRhoOutsideTheUnitIntervalAreRefused)
{
  EXPECT_THROW(TimeScheme("generalised-beta", 0.5), std::invalid_argument);
  EXPECT_THROW(TimeScheme("two-step", 1.5), std::invalid_argument);
  EXPECT_THROW(TimeScheme("two-step", -0.1), std::invalid_argument);
}
