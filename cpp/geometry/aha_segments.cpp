#include "geometry/aha_segments.h"
#include <cmath>

namespace heart
{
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
  const AhaLevel level = aha_level(g, x);
  if (level == apex)
    return 17;
  // Clockwise angle from the anterior insertion, in [0, 360).
  const double phi = std::atan2(x[1], x[0]) * 180 / M_PI;
  const auto wrap = [](double a) { return a - 360 * std::floor(a / 360); };
  const double s = wrap(g.anchor_deg - phi);
  if (level == apical)
  {
    // Septal sector centred on the septum, i.e. 60 degrees past the insertion.
    const int k = int(wrap(s - 15) / 90);
    return 13 + (k + 1) % 4;
  }
  const int k = int(s / 60);
  return (level == basal ? 1 : 7) + (k + 1) % 6;
}
} // namespace heart
