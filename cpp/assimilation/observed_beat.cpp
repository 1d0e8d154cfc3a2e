#include "assimilation/observed_beat.h"
#include "geometry/surface_normals.h"
#include "io/units.h"

#include <cmath>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
using units::mm, units::ml;

/// The index of the step that ends at t_ms, checked.
int step_at(double t_ms, double dt_ms, int steps, const std::string& what)
{
  const double n = std::round(t_ms / dt_ms);
  if (!(std::abs(n * dt_ms - t_ms) <= 1e-6 * dt_ms) or n < 1 or n > steps)
    throw InputError(fmt::format("{}: the observation time {} ms is not a time step of the beat "
                                 "(every {} ms from {} to {} ms; for the phases of a cine "
                                 "examination, `heart fit` writes patient.toml with its time grid)",
                                 what, t_ms, dt_ms, dt_ms, steps * dt_ms));
  return int(n);
}
} // namespace

ObservedBeat::ObservedBeat(const HeartModel& model, const Config& config,
                           const Observations& observations)
    : _beat(model, config), _dt(config.real("time.dt_ms") * units::ms),
      _halvings(int(config.integer("time.max_halvings")))
{
  if (!config.lists("estimation.groups").empty())
    _parameters.emplace(config, _beat.segment_of_dofs(), model.mesh->comm());
  const double dt_ms = config.real("time.dt_ms");
  _steps = steps_per_beat(config) * int(config.integer("time.beats"));

  // The distinct observed points, and the row each belongs to.
  std::map<std::array<double, 3>, std::size_t> point_index;
  std::vector<std::array<double, 3>> points;
  for (std::size_t r = 0; r < observations.displacements.size(); ++r)
  {
    const auto& d = observations.displacements[r];
    auto [it, added] = point_index.try_emplace(d.x_mm, points.size());
    if (added)
      points.push_back({d.x_mm[0] * mm, d.x_mm[1] * mm, d.x_mm[2] * mm});
    _point_of_row.push_back(it->second);
    _displacement_rows[step_at(d.t_ms, dt_ms, _steps, "--observations")].push_back(r);
  }
  _points = std::make_unique<PointObservation>(model, _beat.problem().space(), points);
  if (config.string("observation.components") == "normal")
  {
    std::vector<Vec3> points_mm;
    for (const auto& x : points)
      points_mm.push_back({x[0] / mm, x[1] / mm, x[2] / mm});
    // The observed points of a fit are its surface nodes, written to 17 digits.
    try
    {
      _normals = surface_normals(model, points_mm, 1e-3);
    }
    catch (const InputError& e)
    {
      throw InputError(fmt::format("--observations with observation.components = \"normal\": {}",
                                   e.what()));
    }
  }
  for (std::size_t r = 0; r < observations.displacements.size(); ++r)
  {
    const auto& u = observations.displacements[r].u_mm;
    if (_normals.empty())
      _measured.insert(_measured.end(), u.begin(), u.end());
    else
      _measured.push_back(dot(_normals[_point_of_row[r]], u));
  }
  for (std::size_t r = 0; r < observations.volumes.size(); ++r)
  {
    const auto& v = observations.volumes[r];
    const bool rv = std::isfinite(v.rv_ml);
    if (rv and !_beat.has_cavity(1))
      throw InputError("--volumes: the file observes an RV volume, but the heart has no RV");
    _volume_rows[step_at(v.t_ms, dt_ms, _steps, "--volumes")].push_back(r);
    _volume_offset.push_back(_measured.size());
    _rv_observed.push_back(rv);
    _measured.push_back(v.lv_ml);
    if (rv)
      _measured.push_back(v.rv_ml);
  }
  _preloaded = _beat.preload(config);
  // From end-diastole: the preloaded displacements and volumes, subtracted
  // from every prediction. The preload is passive, so their derivatives are
  // unchanged.
  if (config.string("observation.origin") == "end-diastole")
  {
    _origin = (*_points)(_preloaded.u);
    _volume_origin = {_preloaded.cavity[0].volume, _preloaded.cavity[1].volume};
  }
  else
    _origin.assign(3 * points.size(), 0.0);
}

const SegmentParameters& ObservedBeat::parameters() const
{
  if (!_parameters)
    throw InputError("estimation.groups is empty: there is nothing to estimate");
  return *_parameters;
}

ObservedBeat::Prediction ObservedBeat::predict(const std::vector<double>& theta,
                                               bool with_tangents, const StepObserver& observer)
{
  if (!theta.empty())
  {
    const auto [sigma0, k0] = parameters().fields(theta);
    _beat.set_contractility(sigma0, k0);
  }
  const std::size_t n_parameters = with_tangents ? parameters().size() : 0;
  const std::size_t values = _measured.size();
  Prediction p{std::vector<double>(values, 0.0),
               std::vector<std::vector<double>>(n_parameters, std::vector<double>(values, 0.0))};
  BeatState s = _preloaded;
  std::vector<BeatState> ds(n_parameters, zero_tangent(s));
  for (int n = 1; n <= _steps; ++n)
  {
    // The tangent of every step taken, halves included, before the next.
    s = _beat.advance_adaptively(
        s, _dt, _halvings,
        [&](const BeatState& before, const BeatState& after, double h)
        {
          if (with_tangents)
            ds = _beat.tangent(before, after, ds, _parameters->directions(), h);
        });
    if (observer)
      observer(s, ds);
    // H of the state and of each tangent (the derivative of a change from a
    // fixed origin: none), in mm and ml.
    const auto observe = [&](const BeatState& state, bool from_origin, std::vector<double>& out)
    {
      if (auto rows = _displacement_rows.find(n); rows != _displacement_rows.end())
      {
        const std::vector<double> u = (*_points)(state.u);
        for (std::size_t r : rows->second)
        {
          const std::size_t point = _point_of_row[r];
          Vec3 d;
          for (int c = 0; c < 3; ++c)
            d[c] = (u[3 * point + c] - (from_origin ? _origin[3 * point + c] : 0.0)) / mm;
          if (_normals.empty())
            std::copy(d.begin(), d.end(), out.begin() + 3 * r);
          else
            out[r] = dot(_normals[point], d);
        }
      }
      if (auto rows = _volume_rows.find(n); rows != _volume_rows.end())
        for (std::size_t r : rows->second)
        {
          const auto volume = [&](int c)
          { return (state.cavity[c].volume - (from_origin ? _volume_origin[c] : 0.0)) / ml; };
          out[_volume_offset[r]] = volume(0);
          if (_rv_observed[r])
            out[_volume_offset[r] + 1] = volume(1);
        }
    };
    observe(s, true, p.values);
    for (std::size_t j = 0; j < n_parameters; ++j)
      observe(ds[j], false, p.derivatives[j]);
  }
  return p;
}
} // namespace heart
