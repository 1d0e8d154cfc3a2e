// A heart beat of a coarse LV: the phases come out of the coupling in the
// right order, flows have the right signs, and the cavity volume balances
// the outflow. Collective: runs serially and on two ranks.
#include "mechanics/heart_beat.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
struct Beat
{
  std::vector<StepReport> steps;
  double start_volume, dt;
};

const Beat& coarse_lv_beat()
{
  static Beat beat = []
  {
    const Config config = Config::load(std::nullopt, {"geometry.kind=lv"});
    // Plain data out, so that no DOLFINx object outlives MPI.
    const HeartModel model = build_heart_model(
        MPI_COMM_WORLD, GenericAnatomy::from_config(config), 9, 70, -70);
    HeartBeat heart(model, config);
    heart.preload(config);
    Beat b{{}, heart.state()[0].volume, 0.005};
    for (int n = 0; n < 160; ++n)
      b.steps.push_back(heart.advance(b.dt));
    return b;
  }();
  return beat;
}
} // namespace

TEST(HeartBeat, PhasesFollowEachOtherInOrderWithTheRightFlows)
{
  const Beat& beat = coarse_lv_beat();
  std::vector<Phase> sequence;
  for (const StepReport& s : beat.steps)
  {
    const CavityState& lv = s.cavity[0];
    if (sequence.empty() or sequence.back() != lv.phase)
      sequence.push_back(lv.phase);
    if (lv.phase == Phase::ejection)
      EXPECT_GT(lv.outflow, 0);
    else if (lv.phase == Phase::filling)
      EXPECT_LT(lv.outflow, 0);
    else
      EXPECT_EQ(lv.outflow, 0);
  }
  // The beat starts at the end of filling, which may last a step or two.
  if (!sequence.empty() and sequence.front() == Phase::filling)
    sequence.erase(sequence.begin());
  const std::vector<Phase> expected = {Phase::isovolumetric_contraction, Phase::ejection,
                                       Phase::isovolumetric_relaxation, Phase::filling};
  EXPECT_EQ(sequence, expected);
}

TEST(HeartBeat, VolumeBalancesTheOutflowAndIsHeldWhileTheValvesAreClosed)
{
  const Beat& beat = coarse_lv_beat();
  double volume = beat.start_volume, edv = 0;
  for (const StepReport& s : beat.steps)
    edv = std::max(edv, s.cavity[0].volume);
  for (const StepReport& s : beat.steps)
  {
    const CavityState& lv = s.cavity[0];
    // V_(n+1) = V_n - dt Q: the balance Newton solves, to its tolerance.
    EXPECT_NEAR(lv.volume, volume - beat.dt * lv.outflow, 1e-9 * edv);
    if (lv.phase == Phase::isovolumetric_contraction or lv.phase == Phase::isovolumetric_relaxation)
      EXPECT_LT(std::abs(lv.volume - volume), 0.01 * edv);
    volume = lv.volume;
  }
}

TEST(HeartBeat, EjectionPressureSitsOnTheArteryAndContractionEjectsBlood)
{
  const Beat& beat = coarse_lv_beat();
  double edv = 0, esv = 1e300, peak = 0;
  const double K = Config().real("circulation.valve_conductance_ml_per_s_per_kpa") * 1e-6 / 1e3;
  for (const StepReport& s : beat.steps)
  {
    const CavityState& lv = s.cavity[0];
    edv = std::max(edv, lv.volume);
    esv = std::min(esv, lv.volume);
    peak = std::max(peak, lv.pressure);
    if (lv.phase == Phase::ejection) // open valve: P_v - P_ar = Q / K
      EXPECT_NEAR(lv.pressure - lv.arterial_pressure, lv.outflow / K, 1e-6 * lv.pressure);
  }
  EXPECT_GT((edv - esv) / edv, 0.3);
  EXPECT_GT(peak, 11e3); // above the aortic pressure it starts from
}
