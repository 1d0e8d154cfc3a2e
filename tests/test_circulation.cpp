// The circulation alone, against closed forms.
#include "circulation/circulation.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
// Paper table 1 (R in Pa s per m^3), C and K chosen here.
const CirculationParameters systemic = {1.15e6 * 1e3, 0.05e6 * 1e3, 1.1e-9, 1e3, 1.3e3, 1e-5};
} // namespace

TEST(Circulation, WithoutFlowTheArteryDecaysWithTimeConstantRpC)
{
  const Circulation c(systemic, true);
  const double tau = systemic.R_p * systemic.C, dt = 5e-3;
  double P_d = 10e3;
  for (int n = 1; n <= 160; ++n)
  {
    P_d = c.distal_pressure(0, P_d, dt);
    const double exact = systemic.P_sv + (10e3 - systemic.P_sv) * std::exp(-n * dt / tau);
    ASSERT_NEAR(P_d / exact, 1, 1e-12) << n;
  }
}

TEST(Circulation, SteadyOutflowGivesPsvPlusRpPlusRcTimesQ)
{
  const Circulation c(systemic, true);
  const double Q = 300e-6, dt = 5e-3; // 300 ml/s
  double P_d = 10e3;
  for (int n = 0; n < 20000; ++n)
    P_d = c.distal_pressure(Q, P_d, dt);
  EXPECT_NEAR(c.arterial_pressure(Q, P_d, dt) / (systemic.P_sv + (systemic.R_p + systemic.R_c) * Q), 1,
              1e-10);
}

TEST(Circulation, ValvesOpenOnlyPastTheirPressuresWithTheRightFlowSigns)
{
  const Circulation c(systemic, true);
  const double dt = 5e-3, P_d = 10e3;
  // Over a step of constant flow Q the Windkessel's distal pressure relaxes
  // exactly, P_d(t + dt) = P_sv + (P_d - P_sv) e + R_p (1 - e) Q with
  // e = exp(-dt / (R_p C)), and P_ar = P_d(t + dt) + R_c Q: the arterial
  // pressure is a + b Q, a the valve's opening pressure.
  const double e_decay = std::exp(-dt / (systemic.R_p * systemic.C));
  const double a = systemic.P_sv + (P_d - systemic.P_sv) * e_decay,
               b = systemic.R_p * (1 - e_decay) + systemic.R_c;
  // Both valves closed between the atrial and the arterial pressure.
  for (double P : {systemic.P_at, 0.5 * (systemic.P_at + a), a})
    EXPECT_EQ(c.outflow(P, P_d, dt).Q, 0) << P;
  // Ejection: Q = K (P - a - b Q), the flow the pressure drop drives.
  const Outflow e = c.outflow(a + 2e3, P_d, dt);
  EXPECT_NEAR(e.Q, systemic.K * 2e3 / (1 + systemic.K * b), 1e-12 * e.Q);
  EXPECT_NEAR(c.arterial_pressure(e.Q, P_d, dt), a + b * e.Q, 1e-12 * a);
  // Filling: negative outflow, from the atrium.
  const Outflow f = c.outflow(systemic.P_at - 500, P_d, dt);
  EXPECT_NEAR(f.Q, -systemic.K * 500, 1e-15);
  // dQ/dP against a central difference, in each regime.
  for (double P : {a + 2e3, systemic.P_at - 500, 0.5 * (systemic.P_at + a)})
  {
    const double h = 1e-3;
    const double fd = (c.outflow(P + h, P_d, dt).Q - c.outflow(P - h, P_d, dt).Q) / (2 * h);
    EXPECT_NEAR(c.outflow(P, P_d, dt).dQ_dP, fd, 1e-9 * std::max(1.0, std::abs(fd)) + 1e-15);
  }
}

TEST(Circulation, TheBackwardEulerDecayConvergesToTheExactOneAtFirstOrder)
{
  // The rational decay is backward Euler for C dP_d/dt + (P_d - P_sv)/R_p =
  // 0: the error at 0.8 s halves with the step, and the rate of eq. 5 is
  // the step's.
  const Circulation c(systemic, false);
  const double tau = systemic.R_p * systemic.C, T = 0.8, P0 = 10e3;
  const double exact = systemic.P_sv + (P0 - systemic.P_sv) * std::exp(-T / tau);
  double error[2];
  for (int k = 0; k < 2; ++k)
  {
    const int n = 160 << k;
    const double dt = T / n;
    double P_d = P0;
    for (int i = 0; i < n; ++i)
    {
      const double next = c.distal_pressure(0, P_d, dt);
      ASSERT_NEAR((next - P_d) / dt, c.distal_rate(0, next), 1e-9 * std::abs((next - P_d) / dt));
      P_d = next;
    }
    error[k] = P_d - exact;
  }
  EXPECT_NEAR(error[0] / error[1], 2, 0.01);
}

TEST(Circulation, DerivativesInTheDistalPressureAndFlowMatchCentralDifferences)
{
  for (bool exact_decay : {true, false})
  {
    const Circulation c(systemic, exact_decay);
    // Steps of 1 Pa in P_d and 0.01 ml/s in Q: the pressures are linear in
    // both (piecewise), so the differences' error is round-off alone.
    const double dt = 5e-3, P_d = 10e3, a = c.arterial_pressure(0, P_d, dt), h = 1;
    const auto central = [&](auto f, double x) { return (f(x + h) - f(x - h)) / (2 * h); };
    // dQ/dP_d in each regime of the valves.
    for (double P : {a + 2e3, systemic.P_at - 500, 0.5 * (systemic.P_at + a)})
    {
      const double fd = central([&](double x) { return c.outflow(P, x, dt).Q; }, P_d);
      EXPECT_NEAR(c.outflow(P, P_d, dt).dQ_dPd, fd, 1e-9 * std::max(1.0, std::abs(fd)) + 1e-15) << P;
    }
    // The Windkessel's pressures in Q (scaled to ml/s) and P_d, with and without flow.
    for (double Q : {300e-6, 0.0})
    {
      const double q = 1e-8; // a step of 0.01 ml/s in Q
      const auto dQ = [&](auto f) { return (f(Q + q * h) - f(Q - q * h)) / (2 * q * h); };
      const auto ar = c.arterial_pressure_partials(Q, dt), dist = c.distal_pressure_partials(Q, dt);
      if (Q > 0)
      {
        EXPECT_NEAR(ar.dQ, dQ([&](double x) { return c.arterial_pressure(x, P_d, dt); }), 1e-6 * ar.dQ);
        EXPECT_NEAR(dist.dQ, dQ([&](double x) { return c.distal_pressure(x, P_d, dt); }), 1e-6 * dist.dQ);
      }
      else
        EXPECT_EQ(ar.dQ, 0); // the valve is closed: no flow reaches the artery
      EXPECT_NEAR(ar.dPd, central([&](double x) { return c.arterial_pressure(Q, x, dt); }, P_d), 1e-9);
      EXPECT_NEAR(dist.dPd, central([&](double x) { return c.distal_pressure(Q, x, dt); }, P_d), 1e-9);
    }
  }
}
