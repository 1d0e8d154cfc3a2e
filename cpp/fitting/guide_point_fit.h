#pragma once
// Guide-point fitting: the deformable model pulled to an analyst's contour
// points instead of the images' edges. Each point pulls the surface it was
// drawn on where that surface is nearest to it, through the surface vertex
// nearest that place, by the point's offset from the surface: the surface
// moves onto the points, and between them the model's elasticity carries it.
#include "fitting/deformable_fit.h"
#include "geometry/heart_model.h"
#include "imaging/guide_points.h"
#include <array>
#include <vector>

namespace heart
{
struct GuidePointTargets
{
  std::vector<PointTarget> targets; ///< this rank's nodes' pulls
  double mean_distance_mm;          ///< the points' mean distance to their surfaces
  std::size_t points;               ///< the points that pull
};

/// The pulls of `points` on the model's surfaces as they are now, each
/// `force_kpa_per_mm` per mm of offset (the LV epicardial points pull the
/// septum's RV side too, where their contour runs: scored_triangles).
/// Collective.
GuidePointTargets guide_point_targets(const HeartModel& model, const GuidePoints& points,
                                      double force_kpa_per_mm);

/// Fits `phase` to `points` from the mesh's current shape:
/// `options.iterations` of `deform` (made with options.image_edges false)
/// pulled by the points, which pull the surfaces where they are nearest at
/// the start of every stage (DeformableFit::set_stage_targets). Returns the
/// points' mean distance (mm) to their surfaces before and after.
/// Collective.
std::array<double, 2> fit_to_guide_points(DeformableFit& deform, const HeartModel& model,
                                          const CineExamination& exam, int phase,
                                          const GuidePoints& points,
                                          const DeformableFitOptions& options);
} // namespace heart
