#include "geometry/aha_segments.h"
#include <algorithm>
#include <cmath>

namespace heart
{
namespace
{
/// An angle (deg) in [0, 360).
double wrap_degrees(double a) { return a - 360 * std::floor(a / 360); }

/// The segment of a level's sector at the clockwise angle s (deg, in [0,
/// 360)) from the anterior insertion.
int sector_segment(AhaLevel level, double s)
{
  if (level == apex)
    return 17;
  if (level == apical)
  {
    // Septal sector centred on the septum, i.e. 60 degrees past the insertion.
    const int k = int(wrap_degrees(s - 15) / 90);
    return 13 + (k + 1) % 4;
  }
  const int k = int(s / 60);
  return (level == basal ? 1 : 7) + (k + 1) % 6;
}
} // namespace

AhaLevel aha_level(const GenericAnatomy& g, const std::array<double, 3>& x)
{
  const double z0 = g.lv_apex_z();
  if (x[2] < z0)
    return apex;
  const double third = (g.base_z - z0) / 3;
  if (x[2] < z0 + third)
    return apical;
  return x[2] < z0 + 2 * third ? mid_ventricular : basal;
}

int aha_segment(const GenericAnatomy& g, const std::array<double, 3>& x)
{
  // Clockwise angle from the anterior insertion, in [0, 360).
  const double phi = std::atan2(x[1], x[0]) * 180 / M_PI;
  return sector_segment(aha_level(g, x), wrap_degrees(g.anchor_deg - phi));
}

std::vector<std::pair<int, int>> aha_neighbours()
{
  // Every sector border lies on a multiple of 15 degrees: the sectors met at
  // the middle of each degree are all there are.
  std::vector<std::pair<int, int>> pairs;
  const auto add = [&](int a, int b)
  {
    if (a != b)
      pairs.emplace_back(std::min(a, b), std::max(a, b));
  };
  const AhaLevel levels[] = {basal, mid_ventricular, apical, apex};
  for (double s = 0.5; s < 360; s += 1)
    for (int l = 0; l < 4; ++l)
    {
      add(sector_segment(levels[l], s), sector_segment(levels[l], wrap_degrees(s + 1)));
      if (l < 3)
        add(sector_segment(levels[l], s), sector_segment(levels[l + 1], s));
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}
} // namespace heart
