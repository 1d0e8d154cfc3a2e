// `heart estimate`: sigma_0 per group of segments from observations, by
// bounded Gauss-Newton with the tangent of the beat (paper section 6).
//
// After every iteration EST/checkpoint.json (written whole, by a rename)
// holds the iterations so far; --resume continues from its last one. The
// optimiser keeps no memory between iterations (no trust region, no
// quasi-Newton update), so a resumed run takes the steps an uninterrupted
// one takes, also one stopped by estimation.max_iterations and resumed with
// more. estimate.json appears only when the estimation has finished, and the
// checkpoint then goes: a checkpoint in EST is an unfinished estimation,
// which a new run there does not overwrite.
#include "app/commands.h"
#include "assimilation/gauss_newton.h"
#include "assimilation/observed_beat.h"
#include "assimilation/posterior.h"
#include "assimilation/smoothness_prior.h"
#include "io/errors.h"
#include "io/result_directory.h"
#include "io/stopwatch.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
using json = nlohmann::json;

/// sigma_0 (kPa) of each group in truth.json beside the observations, where
/// the group's segments share one value; null elsewhere. Empty if none.
json group_truth(const std::filesystem::path& observations, const SegmentParameters& parameters)
{
  const auto file = observations.parent_path() / "truth.json";
  if (!std::filesystem::is_regular_file(file))
    return {};
  try
  {
    const json truth = json::parse(std::ifstream(file)).at("segment_sigma0_kpa");
    json out = json::array();
    for (const auto& group : parameters.groups())
    {
      const double first = truth.at(group[0] - 1).get<double>();
      bool uniform = true;
      for (int s : group)
        uniform = uniform and truth.at(s - 1).get<double>() == first;
      out.push_back(uniform ? json(first) : json());
    }
    return out;
  }
  catch (const json::exception& e)
  {
    throw InputError(
        fmt::format("'{}' is not a truth of `heart observe`: {}", file.string(), e.what()));
  }
}

/// What makes a checkpoint belong to this estimation: the configuration and
/// the observations. When to stop (estimation.max_iterations, .tolerance)
/// is left out: a resumed run may go on further than the one it continues.
/// So is Newton's budget (solver.max_iterations, time.max_halvings): a beat
/// that converged within a budget is the same beat within a larger one (if
/// none of its steps was halved), so that an estimation stopped by a beat
/// whose Newton failed resumes with more.
std::string fingerprint(Config config, const Observations& o)
{
  config.set_text("estimation.max_iterations", "1");
  config.set_text("estimation.tolerance", "0.5");
  config.set_text("solver.max_iterations", "1");
  config.set_text("time.max_halvings", "0");
  return fmt::format("{:x}", std::hash<std::string>()(config.to_toml(false) + o.displacement_csv()
                                                        + o.volume_csv()));
}

/// The iterations, forward beats and wall time of an unfinished estimation,
/// and the number and point of its last iteration.
struct Checkpoint
{
  json iterations = json::array();
  int forward_beats = 0;
  double wall_time_s = 0;
  int last_iteration = 0;
  std::vector<double> last_theta;
};

/// The checkpoint `file` of the estimation `key`. An InputError when it is
/// missing, malformed, empty or another estimation's, or when it has as many
/// iterations as a run may have (`max_iterations`).
Checkpoint read_checkpoint(const std::filesystem::path& file, const std::string& key,
                           int max_iterations)
{
  Checkpoint c;
  try
  {
    const json checkpoint = json::parse(std::ifstream(file));
    if (checkpoint.value("fingerprint", "") != key)
      throw InputError(fmt::format("--resume: '{}' is the checkpoint of another estimation (other "
                                   "configuration or observations)",
                                   file.string()));
    const json& iterations = checkpoint.at("iterations");
    if (!iterations.is_array() or iterations.empty())
      throw InputError(fmt::format("--resume: '{}' holds no iteration", file.string()));
    c = {iterations, checkpoint.at("forward_beats").get<int>(),
         checkpoint.at("wall_time_s").get<double>(), iterations.back().at("iteration").get<int>(),
         iterations.back().at("sigma0_kpa").get<std::vector<double>>()};
  }
  catch (const json::exception& e)
  {
    throw InputError(fmt::format("--resume: '{}' is missing or not a checkpoint: {}", file.string(),
                                 e.what()));
  }
  if (c.last_iteration >= max_iterations)
    throw InputError(fmt::format("--resume: the checkpoint has {} iterations, "
                                 "estimation.max_iterations is {}",
                                 c.last_iteration, max_iterations));
  return c;
}

json iteration_json(const GaussNewtonIteration& it, int number)
{
  return {{"iteration", number},
          {"sigma0_kpa", it.theta},
          {"cost", it.cost},
          {"gradient_norm", it.gradient_norm},
          {"wall_time_s", it.wall_time_s}};
}

/// iterations.csv: one row per iteration of `history` (iteration_json's).
std::string iterations_csv(const json& history, std::size_t parameters)
{
  std::ostringstream csv;
  csv << "iteration,cost,gradient_norm,wall_time_s";
  for (std::size_t j = 0; j < parameters; ++j)
    csv << ",sigma0_" << j + 1 << "_kpa";
  csv << "\n";
  for (const json& it : history)
  {
    csv << it["iteration"].get<int>() << "," << it["cost"].get<double>() << ","
        << it["gradient_norm"].get<double>() << "," << it["wall_time_s"].get<double>();
    for (double t : it["sigma0_kpa"].get<std::vector<double>>())
      csv << "," << t;
    csv << "\n";
  }
  return csv.str();
}

/// A number for JSON: null when not finite.
json finite(double x) { return std::isfinite(x) ? json(x) : json(); }

/// The estimate `theta` of each group, its uncertainty `post`, and its error
/// where the observations' `truth` (group_truth) knows the group's sigma_0.
json estimate_json(const SegmentParameters& parameters, const std::vector<double>& theta,
                   const Posterior& post, const json& truth)
{
  json estimate = {{"groups", json::array()},
                   {"group_names", json::array()},
                   {"sigma0_kpa", theta},
                   {"std_kpa", json::array()},
                   {"correlation", json::array()},
                   {"singular_values", post.singular_values},
                   {"noise_std_estimated", post.noise_std}};
  for (std::size_t j = 0; j < parameters.size(); ++j)
  {
    estimate["groups"].push_back(parameters.groups()[j]);
    estimate["group_names"].push_back(parameters.name(j));
    estimate["std_kpa"].push_back(finite(post.std[j]));
    json row = json::array();
    for (double c : post.correlation[j])
      row.push_back(finite(c));
    estimate["correlation"].push_back(row);
  }
  if (!truth.empty())
  {
    estimate["truth_kpa"] = truth;
    estimate["error_percent"] = json::array();
    for (std::size_t j = 0; j < parameters.size(); ++j)
      estimate["error_percent"].push_back(
          truth[j].is_null()
              ? json()
              : finite(100 * (theta[j] - truth[j].get<double>()) / truth[j].get<double>()));
  }
  return estimate;
}

/// Where an estimation's time went: the beats' parts (`split`), all its
/// beats, and the optimiser besides them.
json time_split_json(const BeatTimings& split, double beats, double optimiser)
{
  return {{"assembly", split.assembly},
          {"linear_solve", split.linear_solve},
          {"coupling_0d", split.coupling},
          {"active_law", split.active_law},
          {"tangent_assembly", split.tangent_assembly},
          {"tangent_solve", split.tangent_solve},
          {"beats", beats},
          {"optimiser", optimiser}};
}

/// The error of the beat at `theta` that failed (`why`), and what the
/// checkpoint keeps of the `kept` iterations before it.
std::string failed_beat(const std::vector<double>& theta, const std::string& why,
                        const std::filesystem::path& checkpoint, std::size_t kept)
{
  const std::string iterations
      = kept == 1 ? std::string("iteration") : fmt::format("{} iterations", kept);
  return fmt::format("the beat at sigma_0 = [{:.6g}] kPa: {}; {}", fmt::join(theta, ", "), why,
                     kept == 0 ? std::string("no iteration had finished")
                               : fmt::format("'{}' keeps the {} before it (--resume continues "
                                             "from there, with a larger solver.max_iterations "
                                             "or time.max_halvings)",
                                             checkpoint.string(), iterations));
}
} // namespace

void run_estimate(const Config& config, const std::optional<std::filesystem::path>& mesh_file,
                  const std::optional<std::filesystem::path>& observations_file,
                  const std::optional<std::filesystem::path>& volumes_file,
                  const std::filesystem::path& out, bool resume, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  if (!observations_file and !volumes_file)
    throw InputError("give the observations: --observations FILE.csv and/or --volumes FILE.csv");
  const auto checkpoint_file = out / "checkpoint.json";
  if (!resume and std::filesystem::exists(checkpoint_file))
    throw InputError(fmt::format("'{}' holds an unfinished estimation: continue it with --resume, "
                                 "or remove it to start afresh",
                                 checkpoint_file.string()));
  const Observations observations = Observations::read(observations_file, volumes_file);
  const HeartModel model = load_heart(config, mesh_file, comm);
  ObservedBeat beat(model, config, observations);
  const SegmentParameters& parameters = beat.parameters();
  std::vector<double> theta0 = parameters.initial(config);
  const json truth = group_truth(observations_file ? *observations_file : *volumes_file, parameters);
  const std::vector<double>& y = beat.measured();
  if (y.size() <= parameters.size())
    throw InputError(fmt::format("{} observed values cannot determine {} parameters", y.size(),
                                 parameters.size()));

  // The prior's weight is relative to the configured sigma_0.
  if (config.real("estimation.smoothing") > 0 and config.real("active.sigma0_kpa") <= 0)
    throw InputError("estimation.smoothing weighs differences of sigma_0 against "
                     "active.sigma0_kpa, which is 0: set it to a typical sigma_0");
  const SmoothnessPrior prior(parameters.groups(), config.real("estimation.smoothing"), y,
                              config.real("active.sigma0_kpa"));

  ResultDirectory results(comm, out);
  const std::string key = fingerprint(config, observations);
  const int max_iterations = int(config.integer("estimation.max_iterations"));
  Checkpoint earlier;
  if (resume)
  {
    earlier = read_checkpoint(checkpoint_file, key, max_iterations);
    theta0 = earlier.last_theta;
    spdlog::info("resuming after iteration {}", earlier.last_iteration);
  }
  json history = earlier.iterations;
  int forward_beats = earlier.forward_beats;
  const double earlier_time = earlier.wall_time_s;
  const int done = earlier.last_iteration;

  // r = H(beat(theta)) - y and its Jacobian, then the prior's rows; the last
  // point's observed part is kept for the posterior.
  std::vector<double> last_theta, last_r;
  std::vector<std::vector<double>> last_J;
  double beats_time = 0;
  const auto residual = [&](const std::vector<double>& theta, std::vector<double>& r,
                            std::vector<std::vector<double>>& J)
  {
    Stopwatch watch(beats_time);
    ObservedBeat::Prediction p = [&]
    {
      try
      {
        return beat.predict(theta, true);
      }
      catch (const ComputationError& e)
      {
        throw ComputationError(failed_beat(theta, e.what(), checkpoint_file, history.size()));
      }
    }();
    ++forward_beats;
    r = p.values;
    for (std::size_t i = 0; i < r.size(); ++i)
      r[i] -= y[i];
    J = std::move(p.derivatives);
    last_theta = theta;
    last_r = r;
    last_J = J;
    prior.append(theta, r, J);
  };
  const auto monitor = [&](int it, const GaussNewtonIteration& state)
  {
    if (it == 0 and resume)
      return; // the checkpoint's last iteration again
    GaussNewtonIteration s = state;
    s.wall_time_s += earlier_time;
    history.push_back(iteration_json(s, done + it));
    results.write_now("checkpoint.json", json({{"fingerprint", key},
                                               {"iterations", history},
                                               {"forward_beats", forward_beats},
                                               {"wall_time_s", s.wall_time_s}})
                                             .dump(1));
    const double per_iteration = it > 0 ? state.wall_time_s / it : state.wall_time_s;
    spdlog::info("iteration {}: cost {:.6g}  step {:.2e}  sigma_0 [{:.5g}] kPa  ({:.0f} s, at "
                 "most {:.0f} s left)",
                 done + it, s.cost, s.relative_step,
                 fmt::join(s.theta, ", "), s.wall_time_s,
                 per_iteration * (max_iterations - done - it));
  };
  const GaussNewtonSettings settings = {config.real("estimation.lower_kpa"),
                                        config.real("estimation.upper_kpa"),
                                        config.real("estimation.tolerance"), max_iterations - done};
  GaussNewton optimiser(settings, y.size() + prior.size(), residual, monitor);
  double solve_time = 0;
  const GaussNewton::Result result = [&]
  {
    Stopwatch watch(solve_time);
    return optimiser.solve(theta0);
  }();
  const double optimiser_time = solve_time - beats_time;
  if (last_theta != result.theta)
  {
    std::vector<double> r;
    std::vector<std::vector<double>> J;
    residual(result.theta, r, J);
  }
  const Posterior post = posterior(last_r, last_J, result.theta, prior.jacobian(parameters.size()));

  json estimate = estimate_json(parameters, result.theta, post, truth);
  estimate.update({{"converged", result.converged},
                   {"reason", result.reason},
                   {"iterations", history},
                   {"forward_beats", forward_beats},
                   {"observed_values", y.size()},
                   {"observed_components", config.string("observation.components")},
                   {"smoothing", config.real("estimation.smoothing")},
                   {"smoothing_pairs", prior.size()}});
  estimate["time_split_s"] = time_split_json(beat.beat().timings(), beats_time, optimiser_time);
  estimate["factorisations"] = beat.beat().timings().factorisations;
  results.write_text("iterations.csv", iterations_csv(history, parameters.size()));
  if (!result.converged)
    throw ComputationError(fmt::format("the estimation did not converge in {} iterations ({}); "
                                       "the iterations so far are in {}",
                                       done + result.iterations, result.reason,
                                       checkpoint_file.string()));
  estimate["wall_time_s_all_runs"]
      = earlier_time
        + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  results.commit(estimate, start, "estimate.json");
  // Its iterations are in estimate.json: what is left is no unfinished run.
  results.remove_now(checkpoint_file.filename());
}
} // namespace heart
