#pragma once
// A tetrahedron by its four vertices.
#include "geometry/vec3.h"

namespace heart
{
using Tetrahedron = std::array<Vec3, 4>;

/// Positive when the edges from vertex 0 to 1, 2 and 3 are right-handed.
inline double signed_volume(const Tetrahedron& t)
{
  return dot(t[1] - t[0], cross(t[2] - t[0], t[3] - t[0])) / 6;
}
} // namespace heart
