// Heart beats of a coarse LV: the mesh volume follows the valve flows of
// the pressures and the phases come in order, prescribed pressures
// reproduce a coupled beat, a released heart follows the discrete energy
// balance (backward Euler) and keeps its energy to second order (the
// trapezoidal rule), backward Euler converges at first order in time and
// the two-step rule at second, and the electrical input rises at the times
// the geometry gives.
// Collective: runs serially and on two ranks.
#include "activation/activation.h"
#include "io/units.h"
#include "mechanics/heart_beat.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <numeric>
#include <unistd.h>

using namespace heart;

namespace
{
using units::kpa;

int rank()
{
  int r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

HeartModel coarse_lv(const Config& config, MPI_Comm comm = MPI_COMM_WORLD, double size_mm = 9)
{
  return build_heart_model(comm, GenericAnatomy::from_config(config), size_mm, 70, -70);
}

/// A file with this text that every rank of `comm` sees, removed at the end.
class SharedFile
{
public:
  SharedFile(MPI_Comm comm, const std::string& text) : _comm(comm)
  {
    int rank;
    MPI_Comm_rank(comm, &rank);
    static int count = 0;
    long id = rank == 0 ? long(getpid()) * 1000 + count++ : 0;
    MPI_Bcast(&id, 1, MPI_LONG, 0, comm);
    path = (std::filesystem::temp_directory_path() / fmt::format("heart-test-{}.csv", id)).string();
    if (rank == 0)
      std::ofstream(path) << text;
    MPI_Barrier(comm);
  }
  ~SharedFile()
  {
    MPI_Barrier(_comm);
    int rank;
    MPI_Comm_rank(_comm, &rank);
    if (rank == 0)
      std::filesystem::remove(path);
  }
  std::string path;

private:
  MPI_Comm _comm;
};

/// The cavities after each of `steps` steps of dt from the preload, and the
/// preloaded state.
struct Beat
{
  std::vector<std::array<CavityState, 2>> steps;
  BeatState start;
  double dt;
};

Beat run(const Config& config, int steps, double dt, double size_mm = 9)
{
  // Plain data out, so that no DOLFINx object outlives MPI.
  const HeartModel model = coarse_lv(config, MPI_COMM_WORLD, size_mm);
  HeartBeat heart(model, config);
  Beat b{{}, heart.preload(config), dt};
  BeatState state = b.start;
  for (int n = 0; n < steps; ++n)
  {
    state = heart.advance(state, dt);
    b.steps.push_back(state.cavity);
  }
  return b;
}

/// The coarse LV by backward Euler, whose volume balance over a step is the
/// plain dV = -dt Q that the volume test checks.
const Beat& coarse_lv_beat()
{
  static const Beat beat
      = run(Config::load(std::nullopt, {"geometry.kind=lv", "time.scheme=backward-euler"}), 160,
            0.005);
  return beat;
}

double ejection_fraction(const Beat& beat)
{
  double edv = 0, esv = 1e300;
  for (const auto& s : beat.steps)
  {
    edv = std::max(edv, s[0].volume);
    esv = std::min(esv, s[0].volume);
  }
  return (edv - esv) / edv;
}

/// The LV's peak pressure: the vertex of the parabola through the largest
/// sample and its neighbours. (The largest sample alone misses the peak by
/// up to p'' dt^2 / 8, with a sign that changes irregularly with dt.)
double peak_pressure(const Beat& beat)
{
  std::size_t i = 0;
  for (std::size_t n = 1; n < beat.steps.size(); ++n)
    if (beat.steps[n][0].pressure > beat.steps[i][0].pressure)
      i = n;
  if (i == 0 or i + 1 == beat.steps.size())
    return beat.steps[i][0].pressure;
  const double a = beat.steps[i - 1][0].pressure, b = beat.steps[i][0].pressure,
               c = beat.steps[i + 1][0].pressure;
  return b + (c - a) * (c - a) / (8 * (2 * b - a - c));
}
} // namespace

// The mechanics against the circulation: with a valve open, the mesh volume
// changes by dt times the flow that the step's pressures drive through it,
// K (P_v - P_ar) or K (P_v - P_at) (backward Euler), and it is held while
// both valves are closed, to the balance's Newton tolerance (1e-10 of the
// volume); the pressure rises in isovolumetric contraction and falls in
// isovolumetric relaxation. The beat, from the end of filling, passes the
// four phases once, in order. (The valves' law and the Windkessel alone are
// the circulation's tests: the beat records their values.)
TEST(HeartBeat, MeshVolumeFollowsTheValveFlowsOfThePressuresAndThePhasesComeInOrder)
{
  const Beat& beat = coarse_lv_beat();
  const Config config;
  const double P_at = config.real("circulation.lv_pat_kpa") * kpa;
  const double K = config.real("circulation.valve_conductance_ml_per_s_per_kpa") * 1e-6 / kpa;
  std::vector<Phase> sequence;
  CavityState before = beat.start.cavity[0];
  for (std::size_t n = 0; n < beat.steps.size(); ++n)
  {
    const CavityState& lv = beat.steps[n][0];
    const double dV = lv.volume - before.volume, balance = 1e-10 * before.volume;
    if (lv.phase == Phase::ejection)
    {
      EXPECT_NEAR(dV, -beat.dt * K * (lv.pressure - lv.arterial_pressure), balance) << n;
    }
    else if (lv.phase == Phase::filling)
    {
      EXPECT_NEAR(dV, -beat.dt * K * (lv.pressure - P_at), balance) << n;
    }
    else
    {
      EXPECT_LE(std::abs(dV), balance) << n;
      if (lv.phase == Phase::isovolumetric_contraction)
        EXPECT_GT(lv.pressure, before.pressure) << n;
      else
        EXPECT_LT(lv.pressure, before.pressure) << n;
    }
    if (sequence.empty() or sequence.back() != lv.phase)
      sequence.push_back(lv.phase);
    before = lv;
  }
  // The beat starts at the end of filling, which may last a step or two.
  if (!sequence.empty() and sequence.front() == Phase::filling)
    sequence.erase(sequence.begin());
  const std::vector<Phase> expected = {Phase::isovolumetric_contraction, Phase::ejection,
                                       Phase::isovolumetric_relaxation, Phase::filling};
  EXPECT_EQ(sequence, expected);
}

// The coupled beat's own pressures, prescribed at its step times, give back
// its volumes: the prescribed mode solves the same mechanics, and the
// coupling adds nothing but the pressure.
TEST(HeartBeat, PrescribedPressuresOfACoupledBeatGiveItsVolumes)
{
  const Beat& coupled = coarse_lv_beat();
  std::string csv = fmt::format("t_s,p_lv_kpa\n0,{:.17g}\n", coupled.start.cavity[0].pressure / kpa);
  for (std::size_t n = 0; n < coupled.steps.size(); ++n)
    csv += fmt::format("{:.17g},{:.17g}\n", (n + 1) * coupled.dt, coupled.steps[n][0].pressure / kpa);
  const SharedFile file(MPI_COMM_WORLD, csv);
  const Beat prescribed
      = run(Config::load(std::nullopt, {"geometry.kind=lv", "time.scheme=backward-euler",
                                        "circulation.mode=prescribed",
                                        "circulation.pressure_file=" + file.path}),
            coupled.steps.size(), coupled.dt);
  const double edv = coupled.start.cavity[0].volume;
  for (std::size_t n = 0; n < coupled.steps.size(); ++n)
  {
    EXPECT_NEAR(prescribed.steps[n][0].pressure / coupled.steps[n][0].pressure, 1, 1e-12);
    EXPECT_NEAR(prescribed.steps[n][0].volume, coupled.steps[n][0].volume, 1e-8 * edv)
        << n;
  }
}

// With no activation and no pressure, the heart preloaded to 2 kPa and then
// released oscillates. Without viscosity, the equation of a step tested with
// its own increment du = u_(n+1) - u_n = dt v_(n+1) gives backward Euler's
// discrete energy balance, at every step:
//   E_(n+1) - E_n = -K(v_(n+1) - v_n) - (W'(u_(n+1)) du - W(u_(n+1)) + W(u_n)),
// E = W + K, W the elastic energy (passive law, penalty, springs), K the
// kinetic energy, W' du by a central difference of W along du. Both losses
// are of order dt per unit time: halving the step, the heart keeps more of
// its energy at every common time. With the viscosity eta it decays.
namespace
{
/// The coarse LV inflated to 2 kPa, then released (the pressure falls to 0
/// in 0.1 ms) with the muscle relaxed: it oscillates, damped by the
/// viscosity eta alone.
class ReleasedHeart
{
public:
  ReleasedHeart()
      : _pressure(MPI_COMM_WORLD, "t_s,p_lv_kpa\n0,2\n0.0001,0\n0.2,0\n"),
        _input(MPI_COMM_WORLD, "t_s,u_per_s\n0,-20\n0.2,-20\n")
  {
  }
  Config config(double eta_kpa_s, const std::vector<std::string>& more = {}) const
  {
    // The displacement formulation: its stored energy is one form.
    std::vector<std::string> settings
        = {"geometry.kind=lv", "mechanics.formulation=displacement", "time.scheme=backward-euler",
           "time.period_ms=200", "circulation.mode=prescribed",
           "circulation.pressure_file=" + _pressure.path, "activation.kind=input_file",
           "activation.input_file=" + _input.path, "active.series_modulus_kpa=0",
           "active.mu_kpa_s=0", fmt::format("material.eta_kpa_s={}", eta_kpa_s)};
    settings.insert(settings.end(), more.begin(), more.end());
    return Config::load(std::nullopt, settings);
  }

private:
  SharedFile _pressure, _input;
};
} // namespace

TEST(HeartBeat, ReleasedPrestretchedHeartFollowsTheDiscreteEnergyBalance)
{
  const ReleasedHeart released_heart;
  // The energy after each step over 50 ms.
  const auto released = [&](double eta_kpa_s, int substeps)
  {
    const Config config = released_heart.config(eta_kpa_s);
    const HeartModel model = coarse_lv(config);
    HeartBeat heart(model, config);
    BeatState state = heart.preload(config);
    const std::vector<double> zero(state.u.size(), 0.0);
    const auto energy = [&](const std::vector<double>& u, const std::vector<double>& v)
    {
      BeatState s;
      s.u = u;
      s.v = v;
      return heart.mechanical_energy(s);
    };
    // a + c b.
    const auto axpy = [](const std::vector<double>& a, double c, const std::vector<double>& b)
    {
      std::vector<double> r(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        r[i] = a[i] + c * b[i];
      return r;
    };
    std::vector<double> e = {energy(state.u, state.v)};
    double kinetic = 0, worst_balance = 0;
    for (int n = 0; n < 50 * substeps; ++n)
    {
      const BeatState next = heart.advance(state, 0.001 / substeps);
      e.push_back(energy(next.u, next.v));
      EXPECT_LT(e.back(), e[n]) << eta_kpa_s << " " << substeps << " " << n;
      kinetic = std::max(kinetic, e.back() - energy(next.u, zero));
      if (eta_kpa_s == 0)
      {
        const std::vector<double> du = axpy(next.u, -1, state.u), dv = axpy(next.v, -1, state.v);
        const double h = 1e-3;
        const double dW = (energy(axpy(next.u, h, du), zero) - energy(axpy(next.u, -h, du), zero))
                          / (2 * h);
        const double loss = energy(zero, dv) - energy(zero, zero)
                            + dW - energy(next.u, zero) + energy(state.u, zero);
        worst_balance = std::max(worst_balance, std::abs(e.back() - e[n] + loss) / loss);
      }
      state = next;
    }
    if (eta_kpa_s == 0)
    {
      if (rank() == 0)
        std::printf("energy balance (eta 0, %d sub-steps per ms): worst |E_(n+1) - E_n + losses| "
                    "/ losses %.3g\n",
                    substeps, worst_balance);
      EXPECT_LT(worst_balance, 1e-6) << substeps;
    }
    EXPECT_GT(kinetic, 0.01 * e.front()) << "the released heart moves";
    return e;
  };
  const std::vector<double> coarse = released(0, 1), fine = released(0, 2),
                            damped = released(0.6, 1);
  for (int ms = 1; ms <= 50; ++ms)
    EXPECT_GT(fine[2 * ms], coarse[ms]) << ms << " ms";
  EXPECT_LT(damped.back(), 0.05 * damped.front());
}

// Without viscosity the trapezoidal rule (two-step, rho_inf = 1) keeps the
// released heart's energy to its discretisation error: the largest change
// from 1 ms, once the pressure is gone, to 50 ms falls at second order as
// the step halves (measured from 0.5 to 0.25 ms: 2.08; from 1 to 0.5 ms
// 1.95), and it is a small part of what backward Euler loses.
TEST(HeartBeat, ReleasedHeartKeepsItsEnergyToSecondOrderWithTheTrapezoidalRule)
{
  const ReleasedHeart released_heart;
  const auto worst_change = [&](const std::vector<std::string>& scheme, int substeps)
  {
    const Config config = released_heart.config(0, scheme);
    const HeartModel model = coarse_lv(config);
    HeartBeat heart(model, config);
    BeatState state = heart.preload(config);
    // From 1 ms, once the pressure is gone: the release, within the first
    // step of each, sets an offset of its own.
    for (int n = 0; n < substeps; ++n)
      state = heart.advance(state, 0.001 / substeps);
    const double e0 = heart.mechanical_energy(state);
    double worst = 0;
    for (int n = substeps; n < 50 * substeps; ++n)
    {
      state = heart.advance(state, 0.001 / substeps);
      worst = std::max(worst, std::abs(heart.mechanical_energy(state) - e0) / e0);
    }
    return worst;
  };
  const std::vector<std::string> trapezoidal = {"time.scheme=two-step", "time.rho_inf=1"};
  const double coarse = worst_change(trapezoidal, 1), fine = worst_change(trapezoidal, 2),
               finer = worst_change(trapezoidal, 4), backward_euler = worst_change({}, 1);
  if (rank() == 0)
    std::printf("largest relative energy change, 1 to 50 ms: trapezoidal %.3g (1 ms), %.3g (0.5 "
                "ms), %.3g (0.25 ms); backward Euler %.3g (1 ms)\n",
                coarse, fine, finer, backward_euler);
  EXPECT_NEAR(std::log2(fine / finer), 2, 0.2); // the observed order
  EXPECT_LT(coarse, 0.1 * backward_euler);
}

namespace
{
/// The EF and the peak LV pressure of 0.8 s beats at dt, dt / 2, ..., in
/// `runs` runs.
std::pair<std::vector<double>, std::vector<double>> halving_steps(const Config& config, double dt,
                                                                  int runs = 3)
{
  std::vector<double> ef(runs), peak(runs);
  for (int k = 0; k < runs; ++k)
  {
    const Beat beat = run(config, int(std::lround(0.8 / dt)) << k, dt / (1 << k));
    ef[k] = ejection_fraction(beat);
    peak[k] = peak_pressure(beat);
  }
  return {ef, peak};
}
} // namespace

// Backward Euler is first order: each halving of dt halves the change in the
// ejection fraction and the peak pressure, and from 5 ms to 2.5 ms they
// change by less than 1 %.
TEST(TimeConvergence, HalvingTheStepChangesEjectionFractionAndPeakPressureAtFirstOrder)
{
  const auto [ef, peak] = halving_steps(
      Config::load(std::nullopt, {"geometry.kind=lv", "mechanics.formulation=displacement",
                                  "time.scheme=backward-euler"}),
      0.005);
  EXPECT_LT(std::abs(ef[1] / ef[0] - 1), 0.01);
  EXPECT_LT(std::abs(peak[1] / peak[0] - 1), 0.01);
  EXPECT_NEAR((ef[1] - ef[0]) / (ef[2] - ef[1]), 2, 0.3);
  EXPECT_NEAR((peak[1] - peak[0]) / (peak[2] - peak[1]), 2, 0.3);
}

// The two-step rule against backward Euler on the same steps of 10 and 5
// ms: its errors in the ejection fraction and the peak pressure, against its
// own beat at 1.25 ms (twice finer than the finest step compared, so that
// the reference's own error does not hide its errors), are at least 10
// times smaller than backward Euler's against the same. (Its observed order on the coarse LV
// is not yet the asymptotic 2 at these steps: each cell's activation, the
// valves and |de_c/dt| switch within a step, at a place in it that changes
// with dt, an error of order dt^2 whose constant jumps. The default heart's
// study in the README measures the order.)
TEST(TimeConvergence, TheTwoStepRuleIsTenTimesMoreAccurateThanBackwardEulerOnTheSameSteps)
{
  const auto beats = [](const std::string& scheme, int runs)
  {
    return halving_steps(
        Config::load(std::nullopt, {"geometry.kind=lv", "time.scheme=" + scheme}), 0.01, runs);
  };
  // The two-step beats at 10, 5, 2.5 and 1.25 ms (the reference); backward Euler's at 10 and 5.
  const auto [ef, peak] = beats("two-step", 4);
  const auto [ef_be, peak_be] = beats("backward-euler", 2);
  for (int k = 0; k < 2; ++k)
  {
    const double dt_ms = 10.0 / (1 << k);
    if (rank() == 0)
      std::printf("dt %g ms: EF error two-step %.2e, backward Euler %.2e; peak LV pressure error "
                  "%.2e, %.2e\n",
                  dt_ms, ef[k] / ef[3] - 1, ef_be[k] / ef[3] - 1, peak[k] / peak[3] - 1,
                  peak_be[k] / peak[3] - 1);
    EXPECT_LT(std::abs(ef[k] - ef[3]), std::abs(ef_be[k] - ef[3]) / 10) << dt_ms << " ms";
    EXPECT_LT(std::abs(peak[k] - peak[3]), std::abs(peak_be[k] - peak[3]) / 10) << dt_ms << " ms";
  }
}

namespace
{
/// The time (s) at which the input of each local cell first rises through
/// zero, scanning [0, t_end] in steps of dt and interpolating linearly.
std::vector<double> upstroke_times(const Activation& activation, const HeartModel& model,
                                   double t_end, double dt)
{
  dolfinx::fem::Function<double> u(dg0_space(model.mesh, 1));
  const auto& dofmap = *u.function_space()->dofmap();
  const std::int32_t cells = model.mesh->topology().index_map(3)->size_local();
  std::vector<double> before(cells), onset(cells, NAN);
  for (int n = 0; n * dt <= t_end; ++n)
  {
    activation.fill(u, n * dt);
    for (std::int32_t c = 0; c < cells; ++c)
    {
      const double now = u.x()->array()[dofmap.cell_dofs(c)[0]];
      if (n > 0 and std::isnan(onset[c]) and before[c] <= 0 and now > 0)
        onset[c] = (n - now / (now - before[c])) * dt;
      before[c] = now;
    }
  }
  return onset;
}
} // namespace

// The electrical input rises through zero where U crosses U_lim: for the
// action potential's upstroke U = U_rest + (U_peak - U_rest)(1 - exp(-t/t_up)),
// t_lim = t_up ln((U_peak - U_rest) / (U_peak - U_lim)) after depolarisation.
// The plane wave depolarises a cell at its centroid's height above the apex
// (the mesh's lowest node; the long axis is z) over the configured speed,
// computed here from the geometry; times read from a file (here a pattern
// unrelated to the wave) at the file's time. A uniform input is the file's
// curve, linear between rows and repeated every beat. Per rank, on its own
// mesh.
TEST(Activation, UpstrokesComeAtTheGeometricAndTheFileTimes)
{
  const HeartModel model = coarse_lv(Config::load(std::nullopt, {"geometry.kind=lv"}), MPI_COMM_SELF);
  const auto map = model.mesh->topology().index_map(3);
  std::vector<std::int32_t> cells(map->size_local());
  std::iota(cells.begin(), cells.end(), 0);
  const std::vector<double> x = dolfinx::mesh::compute_midpoints(*model.mesh, 3, cells);
  const auto nodes = model.mesh->geometry().x();
  double apex = INFINITY;
  for (std::size_t i = 2; i < nodes.size(); i += 3)
    apex = std::min(apex, nodes[i]);
  const ActionPotential U;
  const double U_lim = Config().real("activation.threshold_mv");
  const double t_lim = U.upstroke_s * std::log((U.peak_mv - U.rest_mv) / (U.peak_mv - U_lim));
  const double scan = 5e-5, tolerance = 1e-6; // s
  for (double speed : {3.0, 0.6}) // m/s: the default, and slower
  {
    const Activation plane(Config::load(std::nullopt, {"geometry.kind=lv",
                                                       fmt::format("activation.speed_m_per_s={}", speed)}),
                           model);
    const std::vector<double> onset = upstroke_times(plane, model, 0.2, scan);
    for (std::size_t c = 0; c < cells.size(); ++c)
      ASSERT_NEAR(onset[c], (x[3 * c + 2] - apex) / speed + t_lim, tolerance) << speed << " " << c;
  }
  // Depolarised at 0.5 m/s from a point off the axis, in the file.
  std::string csv = "x_mm,y_mm,z_mm,t_ms\n";
  std::vector<double> file_times;
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    file_times.push_back(std::hypot(x[3 * c] - 0.02, x[3 * c + 1], x[3 * c + 2] + 0.01) / 0.5);
    csv += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g}\n", x[3 * c] * 1e3, x[3 * c + 1] * 1e3,
                       x[3 * c + 2] * 1e3, file_times.back() * 1e3);
  }
  const SharedFile times(MPI_COMM_SELF, csv);
  const Activation from_file(Config::load(std::nullopt, {"geometry.kind=lv", "activation.kind=times_file",
                                                         "activation.times_file=" + times.path}),
                             model);
  const std::vector<double> onset = upstroke_times(from_file, model, 0.4, scan);
  for (std::size_t c = 0; c < cells.size(); ++c)
    ASSERT_NEAR(onset[c], file_times[c] + t_lim, tolerance) << c;

  const SharedFile input(MPI_COMM_SELF, "t_s,u_per_s\n0,-10\n0.4,30\n0.8,-10\n");
  const Activation uniform(Config::load(std::nullopt, {"geometry.kind=lv", "activation.kind=input_file",
                                                       "activation.input_file=" + input.path}),
                           model);
  dolfinx::fem::Function<double> a(dg0_space(model.mesh, 1));
  for (auto [t, u] : {std::pair{0.1, 0.0}, {0.4, 30.0}, {0.7, 0.0}, {0.9, 0.0}, {1.2, 30.0}})
  {
    uniform.fill(a, t);
    for (double value : a.x()->array())
      ASSERT_NEAR(value, u, 1e-12) << t;
  }
}
