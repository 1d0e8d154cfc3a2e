#pragma once
// The affine refinement of the placement (paper 4.3): the placed model
// rasterised as a cine volume and registered to the slices by
// cross-correlation. It is kept only where it helps: the correlation must
// improve, and the volume must not change by more than a factor 1.25
// either way (the placement's scales come from the pools' areas, and a
// larger change is a registration gone astray, not a refinement).
#include "geometry/affine_map.h"
#include "geometry/heart_model.h"
#include "imaging/affine_registration.h"
#include "imaging/cine_examination.h"
#include "imaging/heart_placement.h"

#include <string>

namespace heart
{
struct PlacementRefinement
{
  AffineRegistration registration;
  /// Why the registration is not applied; empty when it is.
  std::string warning;
  /// The model's map: the registration after the placement, or the
  /// placement alone when not applied.
  AffineMap map;
};

/// Registers `model` (not yet mapped), carried by `placement` and
/// rasterised on voxels of `voxel_mm`, to the slices of `phase`.
PlacementRefinement refine_placement(const HeartModel& model, const HeartPlacement& placement,
                                     const CineExamination& exam, int phase,
                                     const AffineRegistrationOptions& options, double voxel_mm);
} // namespace heart
