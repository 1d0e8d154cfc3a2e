#pragma once
// Bilinear interpolation of a slice's pixels (pixel (i, j) at i + j * size[0]).
#include <array>
#include <cmath>
#include <optional>
#include <span>

namespace heart
{
/// The intensity at continuous pixel coordinates (i, j); nullopt outside the
/// pixel centres.
inline std::optional<double> bilinear(std::span<const float> pixels, const std::array<int, 2>& size,
                                      double i, double j)
{
  const int i0 = static_cast<int>(std::floor(i)), j0 = static_cast<int>(std::floor(j));
  if (i0 < 0 || j0 < 0 || i0 + 1 >= size[0] || j0 + 1 >= size[1])
    return std::nullopt;
  const double s = i - i0, t = j - j0;
  const auto at = [&](int a, int b) { return double(pixels[a + static_cast<std::size_t>(b) * size[0]]); };
  return (1 - t) * ((1 - s) * at(i0, j0) + s * at(i0 + 1, j0))
         + t * ((1 - s) * at(i0, j0 + 1) + s * at(i0 + 1, j0 + 1));
}
} // namespace heart
