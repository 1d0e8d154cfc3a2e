#include "fitting/guide_point_fit.h"
#include "geometry/surface_triangles.h"
#include "io/units.h"

#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <map>
#include <spdlog/spdlog.h>

namespace heart
{
GuidePointTargets guide_point_targets(const HeartModel& model, const GuidePoints& points,
                                      double force_kpa_per_mm)
{
  // This rank's nodes by their places, to the bit as the gathered triangles
  // give them (facet_triangles):
  // the node a point pulls is found by every rank alike, in every rank's
  // triangles, and pulled by the rank that owns it.
  const auto x = model.mesh->geometry().x();
  std::map<Vec3, std::int32_t> owned;
  for (std::int32_t n = 0; n < model.mesh->geometry().index_map()->size_local(); ++n)
    owned[{x[3 * n] / units::mm, x[3 * n + 1] / units::mm, x[3 * n + 2] / units::mm}] = n;
  GuidePointTargets pulls{{}, 0, 0};
  double distance_sum = 0;
  for (HeartSurface s : heart_surfaces)
  {
    const std::vector<Triangle> surface = scored_triangles(model, s);
    if (surface.empty())
      continue;
    std::vector<Vec3> vertices;
    for (const Triangle& t : surface)
      vertices.insert(vertices.end(), t.begin(), t.end());
    std::ranges::sort(vertices);
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (const Vec3& p : points.surface[static_cast<int>(s)])
    {
      // Where the surface is nearest p, and the surface's vertex nearest
      // that place (of them all, not of the triangle found first: two
      // triangles meeting there must not make the ranks differ).
      Vec3 nearest = closest_point(p, surface[0]);
      for (const Triangle& t : surface)
        if (const Vec3 c = closest_point(p, t); norm(c - p) < norm(nearest - p))
          nearest = c;
      const Vec3 vertex = *std::ranges::min_element(
          vertices, {}, [&nearest](const Vec3& v) { return norm(v - nearest); });
      distance_sum += norm(p - nearest), ++pulls.points;
      if (const auto node = owned.find(vertex); node != owned.end())
        pulls.targets.push_back({node->second, vertex + (p - nearest), force_kpa_per_mm});
    }
  }
  pulls.mean_distance_mm = pulls.points > 0 ? distance_sum / pulls.points : 0;
  return pulls;
}

std::array<double, 2> fit_to_guide_points(DeformableFit& deform, const HeartModel& model,
                                          const CineExamination& exam, int phase,
                                          const GuidePoints& points,
                                          const DeformableFitOptions& options)
{
  const double k = options.edge_force_kpa_per_mm;
  double before = 0; // the first stage's, where the fit starts
  int stage = 0;
  deform.set_stage_targets(
      [&]
      {
        const GuidePointTargets pulls = guide_point_targets(model, points, k);
        if (stage == 0)
          before = pulls.mean_distance_mm;
        spdlog::info("  iteration {}: {} guide points {:.2f} mm from their surfaces",
                     stage++ * options.iterations_per_stage, pulls.points, pulls.mean_distance_mm);
        return pulls.targets;
      });
  // The pools are the images' edges', which a guide-point fit has none of.
  deform.fit(exam, BloodPools{}, phase, options.iterations);
  deform.set_stage_targets({});
  return {before, guide_point_targets(model, points, k).mean_distance_mm};
}
} // namespace heart
