#include "fitting/placement_refinement.h"
#include "synthesis/cine_volume.h"
#include "synthesis/heart_shape.h"
#include "synthesis/model_motion.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
constexpr double largest_volume_change = 1.25;
} // namespace

PlacementRefinement refine_placement(const HeartModel& model, const HeartPlacement& placement,
                                     const CineExamination& exam, int phase,
                                     const AffineRegistrationOptions& options, double voxel_mm)
{
  const MeshMotion motion = carried(model_motion(model), placement.map);
  const HeartShape placed = heart_shape(motion, 0, 0);
  const HeartFrame frame = heart_frame(motion);
  // The grid reaches beyond the band by the room the model may move in.
  constexpr double room_mm = 10;
  const VolumeImage image = cine_volume(placed, voxel_mm, options.band_mm + room_mm);
  spdlog::info("affine refinement: the placed model on {} x {} x {} voxels, {} iterations",
               image.size[0], image.size[1], image.size[2], options.iterations);
  PlacementRefinement out;
  const AffineRegistration& r = out.registration = register_affine(
      image, exam, phase, {placement.centre, frame.base_point, frame.base_normal}, options);
  const double det = r.map.determinant();
  if (!(r.metric_after < r.metric_before))
    out.warning = fmt::format("the correlation did not improve ({:.4f} to {:.4f})",
                              r.metric_before, r.metric_after);
  else if (!(det > 1 / largest_volume_change && det < largest_volume_change))
    out.warning = fmt::format("its determinant {:.3f} is beyond [{:.2f}, {:.2f}]", det,
                              1 / largest_volume_change, largest_volume_change);
  if (!out.warning.empty())
  {
    spdlog::warn("affine refinement not applied, the placement kept: {}", out.warning);
    out.map = placement.map;
    return out;
  }
  spdlog::info("affine refinement: metric {:.4f} to {:.4f} in {} iterations, determinant {:.3f}",
               r.metric_before, r.metric_after, r.iterations, det);
  out.map = r.map.after(placement.map);
  return out;
}
} // namespace heart
