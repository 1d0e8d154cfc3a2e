// `heart observe`: a truth beat seen as the estimation will see it, with
// seeded noise: observations.csv (observation.displacements), volumes.csv
// (observation.volumes), truth.json.
#include "app/commands.h"
#include "io/units.h"
#include "assimilation/observed_beat.h"
#include "assimilation/observed_nodes.h"
#include "geometry/boundary_tags.h"
#include "io/errors.h"
#include "io/result_directory.h"
#include "mechanics/active_law.h"

#include <cmath>
#include <random>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// The observation times (ms): every observation.every_ms over the beats.
std::vector<double> observation_times(const Config& config)
{
  const double every = config.real("observation.every_ms"), dt = config.real("time.dt_ms");
  const double end = config.real("time.period_ms") * config.integer("time.beats");
  const double ratio = every / dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    throw InputError(fmt::format("observation.every_ms = {} is not a multiple of time.dt_ms = {}",
                                 every, dt));
  std::vector<double> t;
  for (int k = 1; k * std::round(ratio) * dt <= end * (1 + 1e-12); ++k)
    t.push_back(k * std::round(ratio) * dt);
  if (t.empty())
    throw InputError(fmt::format("observation.every_ms = {} is longer than the beat ({} ms): "
                                 "nothing would be observed",
                                 every, end));
  return t;
}

double rms(const std::vector<double>& x)
{
  double s = 0;
  for (double v : x)
    s += v * v;
  return x.empty() ? 0 : std::sqrt(s / double(x.size()));
}
} // namespace

void run_observe(const Config& config, const std::optional<std::filesystem::path>& mesh_file,
                 const std::filesystem::path& out, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const bool displacements = config.boolean("observation.displacements"),
             volumes = config.boolean("observation.volumes");
  if (!displacements and !volumes)
    throw InputError("observation.displacements and observation.volumes are both false: "
                     "nothing to observe");
  const std::vector<double> times = observation_times(config);
  const HeartModel model = load_heart(config, mesh_file, comm);
  ResultDirectory results(comm, out);

  Observations o;
  const auto points = displacements ? observed_nodes(model, config)
                                    : std::vector<std::array<double, 3>>{};
  if (displacements and points.empty())
    throw InputError("observation.nodes and observation.per_group give no point to observe");
  for (double t : times)
    for (const auto& p : points)
      o.displacements.push_back({t, {p[0] / units::mm, p[1] / units::mm, p[2] / units::mm}, {0, 0, 0}});
  const bool has_rv = has_facets(model, tags::rv_endocardium);
  if (volumes)
    for (double t : times)
      o.volumes.push_back({t, 0, has_rv ? 0.0 : NAN});
  // The truth's displacements are whole vectors; observation.components is
  // what heart estimate compares of them.
  Config truth_config = config;
  truth_config.set_text("observation.components", "\"vector\"");
  ObservedBeat observed(model, truth_config, o);
  spdlog::info("truth beat: {} points at {} times{}", points.size(), times.size(),
               volumes ? ", and the cavity volumes" : "");
  const std::vector<double> clean = [&]
  {
    try
    {
      return observed.predict({}, false).values;
    }
    catch (const ComputationError& e)
    {
      throw ComputationError(fmt::format("the truth beat: {}", e.what()));
    }
  }();

  // Seeded Gaussian noise, of standard deviation noise x RMS of each kind.
  const std::size_t n_displacement = 3 * o.displacements.size();
  const double noise = config.real("observation.noise");
  const double sd_mm = noise * rms({clean.begin(), clean.begin() + n_displacement});
  const double sd_ml = noise * rms({clean.begin() + n_displacement, clean.end()});
  std::mt19937_64 random(config.integer("observation.seed") + 1);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> y = clean;
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] += (i < n_displacement ? sd_mm : sd_ml) * gauss(random);
  std::size_t k = 0;
  for (auto& d : o.displacements)
    for (double& u : d.u_mm)
      u = y[k++];
  for (auto& v : o.volumes)
  {
    v.lv_ml = y[k++];
    if (std::isfinite(v.rv_ml))
      v.rv_ml = y[k++];
  }

  nlohmann::json truth = {{"segment_sigma0_kpa", nlohmann::json::array()},
                          {"noise", noise},
                          {"seed", config.integer("observation.seed")},
                          {"noise_std_mm", sd_mm},
                          {"noise_std_ml", sd_ml}};
  for (double s : configured_segment_sigma0(config))
    truth["segment_sigma0_kpa"].push_back(s / units::kpa);
  if (displacements)
    results.write_text("observations.csv", o.displacement_csv());
  if (volumes)
    results.write_text("volumes.csv", o.volume_csv());
  results.write_text("truth.json", truth.dump(2) + "\n");
  results.commit({{"points", points.size()},
                  {"times", times.size()},
                  {"rows", o.displacements.size()},
                  {"volume_rows", o.volumes.size()},
                  {"noise_std_mm", sd_mm},
                  {"noise_std_ml", sd_ml}},
                 start);
}
} // namespace heart
