#include "imaging/patch_tracking.h"
#include "imaging/bilinear.h"

#include <algorithm>
#include <cmath>

namespace heart
{
namespace
{
/// The patch's intensities, centred on pixel (i, j), row by row; empty if it
/// leaves the image.
std::vector<double> patch(const CineSlice& slice, int phase, double i, double j, int half)
{
  std::vector<double> values;
  values.reserve((2 * half + 1) * (2 * half + 1));
  for (int b = -half; b <= half; ++b)
    for (int a = -half; a <= half; ++a)
    {
      const auto v = bilinear(slice.frames[phase], slice.geometry.size, i + a, j + b);
      if (!v)
        return {};
      values.push_back(*v);
    }
  return values;
}

/// Normalised cross-correlation; NaN if either is uniform.
double correlation(const std::vector<double>& p, const std::vector<double>& q)
{
  const double n = static_cast<double>(p.size());
  double mp = 0, mq = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    mp += p[k], mq += q[k];
  mp /= n, mq /= n;
  double pq = 0, pp = 0, qq = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
  {
    pq += (p[k] - mp) * (q[k] - mq);
    pp += (p[k] - mp) * (p[k] - mp);
    qq += (q[k] - mq) * (q[k] - mq);
  }
  return pp > 0 && qq > 0 ? pq / std::sqrt(pp * qq) : NAN;
}

/// The vertex of the parabola through (-1, a), (0, b), (1, c), b the
/// largest: in (-0.5, 0.5).
double vertex(double a, double b, double c)
{
  const double curvature = a - 2 * b + c;
  return curvature < 0 ? 0.5 * (a - c) / curvature : 0.0;
}
} // namespace

std::optional<Vec3> match_patch(const CineSlice& slice, int from, int to, const Vec3& x,
                                double patch_mm, double search_mm, double min_correlation)
{
  const SliceGeometry& g = slice.geometry;
  const double pixel = std::min(g.spacing[0], g.spacing[1]);
  const int half = std::max(1, static_cast<int>(std::lround(patch_mm / (2 * pixel))));
  const int reach = std::max(1, static_cast<int>(std::ceil(search_mm / pixel)));
  const auto p = g.pixel(x);
  const std::vector<double> reference = patch(slice, from, p[0], p[1], half);
  if (reference.empty())
    return std::nullopt;

  // The correlation of every whole-pixel shift, one ring beyond the search
  // for the parabola.
  const int side = 2 * reach + 3;
  std::vector<double> score(side * side, NAN);
  const auto at = [&](int a, int b) -> double& { return score[(a + reach + 1) + (b + reach + 1) * side]; };
  for (int b = -reach - 1; b <= reach + 1; ++b)
    for (int a = -reach - 1; a <= reach + 1; ++a)
    {
      const std::vector<double> moved = patch(slice, to, p[0] + a, p[1] + b, half);
      if (moved.empty())
        return std::nullopt;
      at(a, b) = correlation(reference, moved);
      if (std::isnan(at(a, b)))
        return std::nullopt;
    }
  int best_a = 0, best_b = 0;
  for (int b = -reach; b <= reach; ++b)
    for (int a = -reach; a <= reach; ++a)
      if (at(a, b) > at(best_a, best_b))
        best_a = a, best_b = b;
  const double c = at(best_a, best_b);
  if (c < min_correlation)
    return std::nullopt;
  // On the search's edge, a better shift in the ring beyond: the best match
  // lies outside the search, and the parabola's vertex would too.
  const double left = at(best_a - 1, best_b), right = at(best_a + 1, best_b),
               below = at(best_a, best_b - 1), above = at(best_a, best_b + 1);
  if (std::max({left, right, below, above}) > c)
    return std::nullopt;
  const double di = best_a + vertex(left, c, right);
  const double dj = best_b + vertex(below, c, above);
  return (di * g.spacing[0]) * g.row + (dj * g.spacing[1]) * g.column;
}
} // namespace heart
