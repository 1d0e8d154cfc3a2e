#pragma once
// An ellipsoid, the building block of the generic anatomy: axis-aligned, or
// with its long axis tilted about x (the RV's, whose outflow leans over the
// LV's anterior wall at the base).
#include <array>
#include <cmath>

namespace heart
{
struct Ellipsoid
{
  std::array<double, 3> centre;
  std::array<double, 3> semi_axes;
  /// The long (third) axis turned about x through the centre, from +z
  /// towards +y, by this angle: the axis is (0, sin t, cos t).
  double tilt_deg = 0;

  /// x - c in the ellipsoid's own axes.
  std::array<double, 3> body(const std::array<double, 3>& x) const
  {
    const double t = tilt_deg * M_PI / 180, dy = x[1] - centre[1], dz = x[2] - centre[2];
    return {x[0] - centre[0], std::cos(t) * dy - std::sin(t) * dz,
            std::sin(t) * dy + std::cos(t) * dz};
  }

  /// A vector given in the ellipsoid's own axes, in the generic frame: the
  /// inverse of body's turn.
  std::array<double, 3> from_body(const std::array<double, 3>& v) const
  {
    const double t = tilt_deg * M_PI / 180;
    return {v[0], std::cos(t) * v[1] + std::sin(t) * v[2], -std::sin(t) * v[1] + std::cos(t) * v[2]};
  }

  /// rho(x) = |body(x) / a|: < 1 inside, 1 on the surface, > 1 outside.
  double rho(const std::array<double, 3>& x) const
  {
    const std::array<double, 3> b = body(x);
    double s = 0;
    for (int i = 0; i < 3; ++i)
      s += (b[i] / semi_axes[i]) * (b[i] / semi_axes[i]);
    return std::sqrt(s);
  }

  /// Volume of the part below the plane z = h, for an untilted ellipsoid
  /// centred at z = 0: pi a b [(h + c) - (h^3 + c^3) / (3 c^2)].
  double volume_below(double h) const
  {
    const auto [a, b, c] = semi_axes;
    const double z = h - centre[2];
    return M_PI * a * b * ((z + c) - (z * z * z + c * c * c) / (3 * c * c));
  }
};
} // namespace heart
