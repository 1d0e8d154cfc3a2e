// The tangent of a whole beat against central finite differences of whole
// beats: the derivatives in sigma_0 of three groups of segments of the
// displacement at points, the cavity volume, the cavity and the arterial
// pressure, on a coarse LV beat that passes through all four phases.
//
// With alpha = 0 the discrete beat is a smooth function of sigma_0 and the
// finite differences converge to the tangent at second order. With alpha > 0
// the law's |de_c/dt| (frozen at the previous step) has a kink in every cell
// where the contractile strain rate changes sign: the beat is only piecewise
// smooth there, the tangent is its derivative almost everywhere, and finite
// differences that straddle a kink are off by O(h); that case is checked at
// a looser level.
// Collective: runs serially and on two ranks.
#include "assimilation/observed_beat.h"

#include <cmath>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
Config beat_config(const std::string& alpha, const std::string& tangent_solver = "refinement",
                   const std::vector<std::string>& more = {})
{
  // Newton to the floor of round-off, so that finite differences see the
  // discrete map and not its tolerance. The displacement formulation by
  // backward Euler unless `more` names another: each formulation and scheme
  // has a test of its own.
  std::vector<std::string> settings
      = {"geometry.kind=lv", "mesh.size_mm=9", "time.period_ms=400",
         "mechanics.formulation=displacement", "time.scheme=backward-euler",
         "active.alpha=" + alpha, "estimation.tangent_solver=" + tangent_solver,
         "solver.atol=4e-13", "solver.rtol=1e-15", "solver.max_iterations=60",
         "estimation.groups=[[1, 2, 3, 4, 5, 6], [7, 8, 9, 10, 11, 12], [13, 14, 15, 16, 17]]"};
  settings.insert(settings.end(), more.begin(), more.end());
  return Config::load(std::nullopt, settings);
}

const std::vector<double> theta = {120, 80, 60}; // kPa

/// Mid-wall points of the default LV (endocardium 25/65 mm, epicardium 35/75
/// mm), at the equator and near the apex, observed every 50 ms.
Observations observed_points()
{
  Observations o;
  for (int k = 1; k <= 8; ++k)
  {
    for (double phi : {0.0, 90.0, 180.0, 270.0})
    {
      const double a = phi * M_PI / 180;
      o.displacements.push_back({50.0 * k, {30 * std::cos(a), 30 * std::sin(a), 0}, {}});
    }
    o.displacements.push_back({50.0 * k, {21, 0, -50}, {}});
  }
  return o;
}

/// What the test compares: the observed displacements, and per step the LV
/// volume, pressure and arterial pressure.
struct Figures
{
  std::vector<double> displacement, volume, pressure, arterial;
  std::vector<std::vector<double>> d_displacement, d_volume, d_pressure, d_arterial;
  std::vector<int> phases;
};

Figures run(ObservedBeat& beat, const std::vector<double>& theta, bool tangents)
{
  Figures f;
  const std::size_t n = tangents ? theta.size() : 0;
  f.d_volume.resize(n);
  f.d_pressure.resize(n);
  f.d_arterial.resize(n);
  const auto observer = [&](const BeatState& s, const std::vector<BeatState>& ds)
  {
    f.volume.push_back(s.cavity[0].volume);
    f.pressure.push_back(s.cavity[0].pressure);
    f.arterial.push_back(s.cavity[0].arterial_pressure);
    f.phases.push_back(int(s.cavity[0].phase));
    for (std::size_t j = 0; j < ds.size(); ++j)
    {
      f.d_volume[j].push_back(ds[j].cavity[0].volume);
      f.d_pressure[j].push_back(ds[j].cavity[0].pressure);
      f.d_arterial[j].push_back(ds[j].cavity[0].arterial_pressure);
    }
  };
  ObservedBeat::Prediction p = beat.predict(theta, tangents, observer);
  f.displacement = p.values;
  f.d_displacement = p.derivatives;
  return f;
}

/// max |(a - b) / (2 h) - t| / max |t|.
double relative_error(const std::vector<double>& plus, const std::vector<double>& minus, double h,
                      const std::vector<double>& tangent)
{
  double error = 0, scale = 0;
  for (std::size_t i = 0; i < tangent.size(); ++i)
  {
    error = std::max(error, std::abs((plus[i] - minus[i]) / (2 * h) - tangent[i]));
    scale = std::max(scale, std::abs(tangent[i]));
  }
  return error / scale;
}

/// The errors of the central differences with steps h (kPa) in parameter j
/// against the tangent: displacements, LV volume, LV pressure, aortic pressure.
std::array<double, 4> errors(ObservedBeat& beat, const Figures& base, std::size_t j, double h)
{
  std::vector<double> plus = theta, minus = theta;
  plus[j] += h;
  minus[j] -= h;
  const Figures a = run(beat, plus, false), b = run(beat, minus, false);
  const std::array<double, 4> e
      = {relative_error(a.displacement, b.displacement, h, base.d_displacement[j]),
         relative_error(a.volume, b.volume, h, base.d_volume[j]),
         relative_error(a.pressure, b.pressure, h, base.d_pressure[j]),
         relative_error(a.arterial, b.arterial, h, base.d_arterial[j])};
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::cout << fmt::format("group {} h {:6.3f} kPa: relative error of d/dsigma0 of displacements "
                           "{:.2e}, LV volume {:.2e}, LV pressure {:.2e}, aortic pressure {:.2e}\n",
                           j + 1, h, e[0], e[1], e[2], e[3]);
  return e;
}

HeartModel coarse_lv(const Config& config, double size_mm = 9)
{
  return build_heart_model(MPI_COMM_WORLD, GenericAnatomy::from_config(config), size_mm, 70, -70);
}

/// The tangent of parameter j against central differences with steps hs
/// (kPa), each a quarter of the one before: second order, each quartering
/// divides the error by 16, down to 1e-6 at the last.
void expect_second_order(ObservedBeat& beat, const Figures& base, std::size_t j,
                         const std::vector<double>& hs = {0.4, 0.1, 0.025})
{
  std::vector<std::array<double, 4>> e;
  for (double h : hs)
    e.push_back(errors(beat, base, j, h));
  for (int q = 0; q < 4; ++q)
  {
    EXPECT_LT(e.back()[q], 1e-6) << "group " << j + 1 << ", quantity " << q;
    for (std::size_t k = 1; k < e.size(); ++k)
      EXPECT_NEAR(e[k - 1][q] / e[k][q], 16, 3)
          << "group " << j + 1 << ", quantity " << q << ", h " << hs[k];
  }
}
/// Whether the beat passes through every phase, so that the tangent is
/// checked through the valves' switching and both isovolumetric phases.
testing::AssertionResult passes_all_four_phases(const Figures& beat)
{
  for (Phase p : {Phase::isovolumetric_contraction, Phase::ejection,
                  Phase::isovolumetric_relaxation, Phase::filling})
    if (std::find(beat.phases.begin(), beat.phases.end(), int(p)) == beat.phases.end())
      return testing::AssertionFailure() << "the beat has no " << phase_name(p);
  return testing::AssertionSuccess();
}

/// max |a - b| / max |b|.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b)
{
  double error = 0, scale = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
  {
    error = std::max(error, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return error / scale;
}
} // namespace

// Each group is a test of its own, so that CTest spreads them over the cores
// (and two ranks run the first alone: tests/CMakeLists.txt).
class BeatTangentOfGroup : public testing::TestWithParam<std::size_t>
{
};

TEST_P(BeatTangentOfGroup, MatchesCentralDifferencesOfWholeBeatsFallingAsHSquared)
{
  const Config config = beat_config("0");
  const HeartModel model = coarse_lv(config);
  ObservedBeat beat(model, config, observed_points());
  const Figures base = run(beat, theta, true);
  ASSERT_TRUE(passes_all_four_phases(base));
  expect_second_order(beat, base, GetParam());
}

INSTANTIATE_TEST_SUITE_P(BeatTangent, BeatTangentOfGroup, testing::Range<std::size_t>(0, 3));

// The Robin base (springs and dampers in all directions, no Dirichlet
// condition) enters the tangent through ufl.derivative of the same residual;
// one group keeps the test short.
TEST(BeatTangent, WithARobinBaseMatchesCentralDifferencesFallingAsHSquared)
{
  const Config config = beat_config("0", "refinement",
                                    {"boundary.base=robin",
                                     "boundary.base_damping_kpa_s_per_mm=0.01",
                                     "boundary.base_normal_damping_kpa_s_per_mm=0.1"});
  const HeartModel model = coarse_lv(config);
  ObservedBeat beat(model, config, observed_points());
  expect_second_order(beat, run(beat, theta, true), 0);
}

// P2: the fibres and the law's state at the 14 material points of each cell
// (a Quadrature space), through the same forms and linearisation. P2 has 8
// times the dofs: its beats run on a coarser mesh, and one quartering of h
// shows the order (the first case shows it over two).
const double p2_mesh_mm = 15;
const std::vector<double> p2_steps = {0.1, 0.025};

TEST(BeatTangent, AtTheMaterialPointsOfP2MatchesCentralDifferencesFallingAsHSquared)
{
  // Its residual's round-off floor is higher.
  const Config config = beat_config("0", "refinement", {"mechanics.degree=2", "solver.atol=1e-11"});
  const HeartModel model = coarse_lv(config, p2_mesh_mm);
  ObservedBeat beat(model, config, observed_points());
  expect_second_order(beat, run(beat, theta, true), 0, p2_steps);
}

// The mixed formulations: the step's unknowns are the displacement and the
// pressure field, and the tangent solves with their Jacobian.
TEST(BeatTangent, OfTheStabilisedMixedFormulationMatchesCentralDifferencesFallingAsHSquared)
{
  const Config config = beat_config("0", "refinement", {"mechanics.formulation=p1p1-stabilised"});
  const HeartModel model = coarse_lv(config);
  ObservedBeat beat(model, config, observed_points());
  expect_second_order(beat, run(beat, theta, true), 0);
}

TEST(BeatTangent, OfTaylorHoodMatchesCentralDifferencesFallingAsHSquared)
{
  const Config config = beat_config("0", "refinement",
                                    {"mechanics.formulation=taylor-hood", "mechanics.degree=2",
                                     "solver.atol=1e-11"});
  const HeartModel model = coarse_lv(config, p2_mesh_mm);
  ObservedBeat beat(model, config, observed_points());
  expect_second_order(beat, run(beat, theta, true), 0, p2_steps);
}

// The second-order rule: every step reads the state one step earlier and the
// rates (time_scheme.h), and its tangent the same linear map of theirs.
TEST(BeatTangent, OfTheTwoStepRuleMatchesCentralDifferencesFallingAsHSquared)
{
  const Config config = beat_config("0", "refinement", {"time.scheme=two-step", "time.rho_inf=0.5"});
  const HeartModel model = coarse_lv(config);
  ObservedBeat beat(model, config, observed_points());
  const Figures base = run(beat, theta, true);
  ASSERT_TRUE(passes_all_four_phases(base));
  expect_second_order(beat, base, 0);
}

// With alpha > 0 the law's |de_c/dt| kinks where the rate changes sign: the
// tangent holds between the kinks, for backward Euler's frozen rate and for
// the two-step rule's extrapolated one.
TEST(BeatTangent, WithTheStrainRateKinksMatchesCentralDifferencesAlmostEverywhere)
{
  for (const char* scheme : {"backward-euler", "two-step"})
  {
    const Config config = beat_config("1", "refinement", {fmt::format("time.scheme={}", scheme)});
    const HeartModel model = coarse_lv(config);
    ObservedBeat beat(model, config, observed_points());
    const Figures base = run(beat, theta, true);
    for (double e : errors(beat, base, 0, 0.025))
      EXPECT_LT(e, 1e-4) << scheme;
  }
}

// GMRES with the block preconditioner (solver.linear = "gamg") gives the
// direct solver's beat and tangent: the refinement on GMRES's solves, or
// GMRES with the exact K, to 1e-12 of the residual in the tangent (to 1e-8
// in Newton's).
TEST(BeatTangent, OfGmresIsTheDirectSolversBeatAndTangent)
{
  const auto tangent = [](const std::string& linear)
  {
    const Config config = beat_config("0", "refinement",
                                      {"mechanics.formulation=p1p1-stabilised",
                                       "solver.linear=" + linear});
    const HeartModel model = coarse_lv(config);
    ObservedBeat beat(model, config, observed_points());
    return run(beat, theta, true);
  };
  const Figures direct = tangent("mumps"), iterative = tangent("gamg");
  EXPECT_EQ(iterative.phases, direct.phases);
  EXPECT_LT(relative_difference(iterative.displacement, direct.displacement), 1e-8);
  EXPECT_LT(relative_difference(iterative.volume, direct.volume), 1e-8);
  EXPECT_LT(relative_difference(iterative.pressure, direct.pressure), 1e-8);
  EXPECT_LT(relative_difference(iterative.arterial, direct.arterial), 1e-8);
  for (std::size_t j = 0; j < theta.size(); ++j)
  {
    EXPECT_LT(relative_difference(iterative.d_displacement[j], direct.d_displacement[j]), 1e-8)
        << "group " << j + 1;
    EXPECT_LT(relative_difference(iterative.d_volume[j], direct.d_volume[j]), 1e-8)
        << "group " << j + 1;
    EXPECT_LT(relative_difference(iterative.d_pressure[j], direct.d_pressure[j]), 1e-8)
        << "group " << j + 1;
    EXPECT_LT(relative_difference(iterative.d_arterial[j], direct.d_arterial[j]), 1e-8)
        << "group " << j + 1;
  }
}

// The refinement serves the steps where Newton factorised (fewer
// factorisations than "lu"), and its tangent is the fresh factorisation's.
TEST(BeatTangent, RefinementAndFreshFactorisationGiveTheSameTangent)
{
  std::vector<std::vector<double>> d[2];
  long factorisations[2];
  const char* solvers[2] = {"refinement", "lu"};
  for (int k = 0; k < 2; ++k)
  {
    const Config config = beat_config("1", solvers[k]);
    const HeartModel model = coarse_lv(config);
    ObservedBeat beat(model, config, observed_points());
    d[k] = run(beat, theta, true).d_displacement;
    factorisations[k] = beat.beat().timings().factorisations;
  }
  EXPECT_LT(factorisations[0], factorisations[1]);
  for (std::size_t j = 0; j < theta.size(); ++j)
    EXPECT_LT(relative_difference(d[0][j], d[1][j]), 1e-8) << "group " << j + 1;
}
