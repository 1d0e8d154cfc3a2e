#include "geometry/disc_volumes.h"

#include <cmath>
#include <map>
#include <stdexcept>

namespace heart
{
std::optional<double> closed_section_area(const std::vector<Triangle>& surface, const Plane& plane)
{
  // plane_section cuts a shared edge at the very same point in both of its
  // triangles: a closed piece meets every end point exactly twice.
  const auto segments = plane_section(surface, plane.point, plane.normal);
  std::multimap<Vec3, std::size_t> at_end;
  for (std::size_t s = 0; s < segments.size(); ++s)
    for (const Vec3& end : segments[s])
      at_end.emplace(end, s);
  for (auto it = at_end.begin(); it != at_end.end(); it = at_end.upper_bound(it->first))
    if (at_end.count(it->first) != 2)
      return std::nullopt;

  // Walk each polygon round, summing its shoelace terms about the plane's
  // point (near the section, for round-off).
  std::vector<bool> used(segments.size(), false);
  double area = 0;
  for (std::size_t first = 0; first < segments.size(); ++first)
  {
    if (used[first])
      continue;
    double twice = 0;
    std::size_t s = first;
    Vec3 from = segments[s][0], to = segments[s][1];
    while (!used[s])
    {
      used[s] = true;
      twice += dot(cross(from - plane.point, to - plane.point), plane.normal);
      const auto [begin, end] = at_end.equal_range(to);
      for (auto it = begin; it != end; ++it)
        if (it->second != s)
        {
          s = it->second;
          break;
        }
      from = to;
      to = segments[s][0] == from ? segments[s][1] : segments[s][0];
    }
    area += 0.5 * std::abs(twice);
  }
  return area;
}

double disc_volume(const std::vector<Triangle>& surface, const std::vector<Plane>& planes)
{
  if (planes.size() < 2)
    throw std::invalid_argument("disc_volume: discs need two planes at least");
  const Vec3 span = planes.back().point - planes.front().point;
  const double spacing
      = std::abs(dot(span, planes.front().normal)) / static_cast<double>(planes.size() - 1);
  double area = 0;
  for (const Plane& p : planes)
    area += closed_section_area(surface, p).value_or(0.0);
  return area * spacing;
}
} // namespace heart
