#include "fitting/annulus_tracking.h"
#include "fitting/pull_spreading.h"
#include "geometry/surface_triangles.h"
#include "imaging/patch_tracking.h"
#include "io/all_gathered.h"
#include "io/units.h"

#include <algorithm>
#include <cmath>

namespace heart
{
AnnulusTrackingOptions AnnulusTrackingOptions::from_config(const Config& config)
{
  return {config.real("fit.annulus_patch_mm"), config.real("fit.annulus_search_mm"),
          config.real("fit.annulus_min_correlation"), config.real("fit.annulus_spread_mm"),
          config.real("fit.annulus_force_kpa_per_mm"), config.real("fit.slice_reach_mm")};
}

namespace
{
Vec3 node_mm(std::span<const double> x, std::int32_t n)
{
  return (1 / units::mm) * Vec3{x[3 * n], x[3 * n + 1], x[3 * n + 2]};
}
} // namespace

AnnulusTracking::AnnulusTracking(const HeartModel& model, const CineExamination& exam,
                                 const AnnulusTrackingOptions& options)
    : _options(options)
{
  const auto& mesh = *model.mesh;
  _base_nodes = base_nodes(model);

  // Per point: slice, then its place on the slice (mm), gathered.
  std::vector<double> mine;
  const auto x = mesh.geometry().x();
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.long_axis[k].geometry;
    for (std::int32_t n : _base_nodes)
    {
      const Vec3 p = node_mm(x, n);
      const double off_plane = g.pixel(p)[2];
      if (std::abs(off_plane) > options.slice_reach_mm)
        continue;
      const Vec3 on_plane = p - off_plane * g.normal;
      mine.insert(mine.end(), {double(k), on_plane[0], on_plane[1], on_plane[2]});
    }
  }
  // Every rank follows every point: the same images, the same answer.
  const std::vector<double> all = all_gathered(mine, mesh.comm());
  const int phases = exam.phases();
  for (std::size_t r = 0; r < all.size(); r += 4)
  {
    const CineSlice& slice = exam.long_axis[static_cast<std::size_t>(all[r])];
    const Vec3 first = {all[r + 1], all[r + 2], all[r + 3]};
    // The point at `before` in phase `from`, matched in phase `to`; nullopt
    // once lost: what a lost point would match later is unknown.
    const auto step = [&](const std::optional<Vec3>& before, int from, int to) -> std::optional<Vec3>
    {
      if (!before)
        return std::nullopt;
      const auto match = match_patch(slice, from, to, *before, options.patch_mm,
                                     options.search_mm, options.min_correlation);
      return match ? std::optional<Vec3>(*before + *match) : std::nullopt;
    };
    // forwards[m]: phase m reached from phase 0; backwards[m]: reached from
    // phase 0 of the next cycle (index `phases`, phase 0's image).
    std::vector<std::optional<Vec3>> forwards(phases + 1), backwards(phases + 1);
    forwards[0] = first;
    backwards[phases] = first;
    for (int m = 1; m < phases; ++m)
      forwards[m] = step(forwards[m - 1], m - 1, m);
    for (int m = phases - 1; m >= 1; --m)
      backwards[m] = step(backwards[m + 1], (m + 1) % phases, m);
    std::vector<std::optional<Vec3>>& track = _tracks.emplace_back(phases);
    track[0] = first;
    for (int m = 1; m < phases; ++m)
    {
      const double w = double(m) / phases; // of the backward track
      if (forwards[m] && backwards[m])
        track[m] = (1 - w) * *forwards[m] + w * *backwards[m];
      else
        track[m] = forwards[m] ? forwards[m] : backwards[m];
    }
  }
}

std::vector<PointTarget> AnnulusTracking::advance(const HeartModel& model, int phase) const
{
  std::vector<SurfacePull> moved; // where each point was, how it moved
  for (const auto& track : _tracks)
    if (track[phase - 1] && track[phase])
      moved.push_back({{*track[phase - 1], {0, 0, 0}}, *track[phase] - *track[phase - 1]});
  const GaussianMean motion(std::move(moved), _options.spread_mm);
  std::vector<PointTarget> targets;
  const auto x = model.mesh->geometry().x();
  for (std::int32_t n : _base_nodes)
  {
    const Vec3 here = node_mm(x, n);
    if (const std::optional<Vec3> d = motion.at(here)) // none beyond three spreads
      targets.push_back({n, here + *d, _options.force_kpa_per_mm});
  }
  return targets;
}

std::size_t AnnulusTracking::followed(int phase) const
{
  return static_cast<std::size_t>(
      std::ranges::count_if(_tracks, [phase](const auto& track) { return track[phase].has_value(); }));
}
} // namespace heart
