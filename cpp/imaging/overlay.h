#pragma once
// A cine image with curves drawn over it (PNG): the fitted surfaces' sections
// by the image plane, for the eye to check a fit.
#include "imaging/cine_examination.h"
#include <filesystem>

namespace heart
{
struct OverlayCurve
{
  std::vector<std::array<Vec3, 2>> segments; ///< patient coordinates, mm
  std::array<unsigned char, 3> colour;       ///< RGB
};

/// Writes the phase's image of the slice (grey, scaled to its 99th
/// percentile) with the curves, projected onto the plane, as an RGB PNG.
void write_overlay_png(const CineSlice& slice, int phase, const std::vector<OverlayCurve>& curves,
                       const std::filesystem::path& file);
} // namespace heart
