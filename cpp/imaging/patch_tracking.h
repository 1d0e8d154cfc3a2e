#pragma once
// Block matching of an image patch from one phase of a slice to the next:
// the in-plane motion of a point of the image, tangential components
// included, which edges seen along a surface's normal cannot give (the
// mitral annulus slides along the long-axis slices' walls at systole).
#include "imaging/cine_examination.h"
#include <optional>

namespace heart
{
/// Where the square patch of side `patch_mm` centred on the projection of x
/// on `slice` at phase `from` lies at phase `to`: the displacement (mm, in
/// the slice's plane) within `search_mm` along each in-plane axis that
/// maximises the normalised cross-correlation of the two phases'
/// intensities (bilinear), to a fraction of a pixel (a parabola through the
/// best whole-pixel shift and its neighbours, per axis). nullopt when the
/// patch or its search leaves the image, the patch is uniform, the best
/// correlation is below `min_correlation`, or it still rises beyond the
/// search's edge.
std::optional<Vec3> match_patch(const CineSlice& slice, int from, int to, const Vec3& x,
                                double patch_mm, double search_mm, double min_correlation);
} // namespace heart
