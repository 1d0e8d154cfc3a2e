#pragma once
// Where the pixels of an MRI slice lie in patient coordinates (DICOM LPS, mm):
// x = origin + i * spacing[0] * row + j * spacing[1] * column, i the column
// index (along a row), j the row index.
#include "geometry/vec3.h"

#include <cmath>

namespace heart
{
struct SliceGeometry
{
  Vec3 origin;                 ///< centre of pixel (0, 0)
  Vec3 row, column, normal;    ///< unit vectors: along i, along j, row x column
  std::array<double, 2> spacing; ///< mm between columns, between rows
  std::array<int, 2> size;     ///< columns, rows
  double thickness;            ///< mm

  Vec3 point(double i, double j) const
  {
    return origin + (i * spacing[0]) * row + (j * spacing[1]) * column;
  }
  /// Continuous pixel coordinates (i, j) of the projection of x, and its
  /// signed distance from the plane.
  std::array<double, 3> pixel(const Vec3& x) const
  {
    const Vec3 d = x - origin;
    return {dot(d, row) / spacing[0], dot(d, column) / spacing[1], dot(d, normal)};
  }
  double pixel_area() const { return spacing[0] * spacing[1]; }
  /// Whether x lies in the slab the slice images: within half its
  /// thickness of its plane.
  bool holds(const Vec3& x) const { return std::abs(pixel(x)[2]) < 0.5 * thickness; }

  /// A square slice of `pixels` x `pixels` square pixels of `pixel_mm`,
  /// centred on `centre`, along the unit vectors `row` and `column`.
  static SliceGeometry square(const Vec3& centre, const Vec3& row, const Vec3& column, int pixels,
                              double pixel_mm, double thickness_mm)
  {
    const double half = 0.5 * (pixels - 1) * pixel_mm;
    return {centre - half * row - half * column, row, column, cross(row, column),
            {pixel_mm, pixel_mm}, {pixels, pixels}, thickness_mm};
  }
};
} // namespace heart
