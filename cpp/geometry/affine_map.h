#pragma once
// An affine map of space, x -> matrix x + offset (as used in mm).
#include "geometry/vec3.h"

namespace heart
{
struct AffineMap
{
  std::array<std::array<double, 3>, 3> matrix;
  Vec3 offset;

  Vec3 operator()(const Vec3& x) const { return linear(x) + offset; }
  Vec3 linear(const Vec3& x) const
  {
    Vec3 y{0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        y[i] += matrix[i][j] * x[j];
    return y;
  }
  double determinant() const
  {
    const auto& a = matrix;
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
           - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  }
  AffineMap inverse() const
  {
    const auto& a = matrix;
    const double det = determinant();
    AffineMap inv;
    // Entry (i, j) of the inverse: the cofactor of a[j][i] over the determinant.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
      {
        const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
        inv.matrix[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
      }
    inv.offset = -1.0 * inv.linear(offset);
    return inv;
  }

  /// This map after `first`: x -> this(first(x)).
  AffineMap after(const AffineMap& first) const
  {
    AffineMap m{{}, (*this)(first.offset)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          m.matrix[i][j] += matrix[i][k] * first.matrix[k][j];
    return m;
  }

  /// The image of a plane's normal: the inverse transpose applied to it
  /// (the cofactor matrix, up to the determinant's positive factor).
  Vec3 normal(const Vec3& n) const
  {
    const auto& m = matrix;
    const Vec3 c0 = {m[0][0], m[1][0], m[2][0]}, c1 = {m[0][1], m[1][1], m[2][1]},
               c2 = {m[0][2], m[1][2], m[2][2]};
    const Vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    return normalised(n[0] * r0 + n[1] * r1 + n[2] * r2);
  }
};
/// The turn about the z axis by `deg`, from +x towards +y.
inline AffineMap turn_about_z(double deg)
{
  const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  return {{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}}, {0, 0, 0}};
}
} // namespace heart
