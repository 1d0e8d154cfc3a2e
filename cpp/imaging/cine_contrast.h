#pragma once
// The intensities of the tissue classes in the synthetic images: a
// bright-blood (SSFP) cine, and a tagged gradient echo where the tags are laid
// in the myocardium and the static tissue while the blood washes them out.
#include <algorithm>

namespace heart
{
/// What a voxel holds: fractions of blood and myocardium as rasterised (the
/// blood no more than the myocardium leaves), the rest background.
struct VoxelFractions
{
  double blood, myocardium, rest;

  static VoxelFractions of(double blood_fraction, double myocardium_fraction)
  {
    const double b = std::min(blood_fraction, 1 - myocardium_fraction);
    return {b, myocardium_fraction, std::max(0.0, 1 - b - myocardium_fraction)};
  }
};

struct CineContrast
{
  static constexpr double blood = 300, myocardium = 80, background = 30;

  /// The noiseless signal of a voxel.
  static double signal(const VoxelFractions& v)
  {
    return blood * v.blood + myocardium * v.myocardium + background * v.rest;
  }
};
struct TaggedContrast
{
  static constexpr double blood = 120, myocardium = 200, background = 100;
};
} // namespace heart
