#pragma once
// The image a short-axis slice's LV endocardium is sought on: the muscle
// inside the LV blood pool painted as blood. The pool is the convex hull of
// the bright region (imaging/blood_pools), and the papillary muscles and
// trabeculae stand in it as dark islands and bays, most of all at
// end-systole; their edges would pull the endocardium into the cavity,
// where an analyst's contour goes round them.
#include "imaging/blood_pools.h"
#include <vector>

namespace heart
{
/// `image` (on a slice of geometry `g`) with each pixel of the LV pool
/// (`labels`) darker than `classes`' blood threshold set to the blood's mean.
std::vector<float> lv_cavity_image(const SliceGeometry& g, const std::vector<float>& image,
                                   const std::vector<std::uint8_t>& labels,
                                   const IntensityMixture& classes);
} // namespace heart
