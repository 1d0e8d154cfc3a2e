#pragma once
// A heart shape imaged as a noiseless cine volume: the image the affine
// registration moves onto a patient's slices.
#include "imaging/affine_registration.h"
#include "synthesis/heart_shape.h"

namespace heart
{
/// The cine contrast of `heart` on a grid of `voxel_mm` over its bounding
/// box widened by `margin_mm` on every side, each voxel's fractions from
/// the slice rasteriser (2 x 2 x 2 samples).
VolumeImage cine_volume(const HeartShape& heart, double voxel_mm, double margin_mm);
} // namespace heart
