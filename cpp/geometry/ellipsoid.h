#pragma once
// An axis-aligned ellipsoid: the building block of the generic anatomy.
#include <array>
#include <cmath>

namespace heart
{
struct Ellipsoid
{
  std::array<double, 3> centre;
  std::array<double, 3> semi_axes;

  /// rho(x) = |(x - c) / a|: < 1 inside, 1 on the surface, > 1 outside.
  double rho(const std::array<double, 3>& x) const
  {
    double s = 0;
    for (int i = 0; i < 3; ++i)
    {
      const double t = (x[i] - centre[i]) / semi_axes[i];
      s += t * t;
    }
    return std::sqrt(s);
  }

  /// Volume of the part below the plane z = h (for an ellipsoid centred at
  /// z = 0): pi a b [(h + c) - (h^3 + c^3) / (3 c^2)].
  double volume_below(double h) const
  {
    const auto [a, b, c] = semi_axes;
    const double z = h - centre[2];
    return M_PI * a * b * ((z + c) - (z * z * z + c * c * c) / (3 * c * c));
  }
};
} // namespace heart
