#pragma once
// The intensities of the tissue classes in the synthetic images: a
// bright-blood (SSFP) cine, and a tagged gradient echo where the tags are laid
// in the myocardium and the static tissue while the blood washes them out.
#include <algorithm>

namespace heart
{
struct CineContrast
{
  static constexpr double blood = 300, myocardium = 80, background = 30;

  /// The noiseless signal of a voxel holding these fractions of blood and
  /// myocardium (the blood no more than the myocardium leaves), the rest
  /// background.
  static double signal(double blood_fraction, double myocardium_fraction)
  {
    const double b = std::min(blood_fraction, 1 - myocardium_fraction);
    const double rest = std::max(0.0, 1 - b - myocardium_fraction);
    return blood * b + myocardium * myocardium_fraction + background * rest;
  }
};
struct TaggedContrast
{
  static constexpr double blood = 120, myocardium = 200, background = 100;
};
} // namespace heart
