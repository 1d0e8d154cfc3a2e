#pragma once
// The edges of one image of a slice, as the deformable model searches them
// (paper section 4.4): along a direction in the plane, the point where the
// smoothed intensity changes fastest.
#include "imaging/cine_examination.h"
#include <optional>

namespace heart
{
/// Which way the intensity must change along the search direction.
enum class EdgeKind { rising, falling, either };

class SliceEdges
{
public:
  /// The phase's image smoothed by a Gaussian of `sigma_mm`.
  SliceEdges(const CineSlice& slice, int phase, double sigma_mm);

  const SliceGeometry& geometry() const { return _geometry; }

  /// Bilinear intensity at the projection of x on the plane; nullopt
  /// outside the image.
  std::optional<double> intensity(const Vec3& x) const;

  /// The signed distance (mm, along the unit in-plane `direction`) from x
  /// to the strongest edge of `kind` within `reach_mm`, and the edge's
  /// strength (intensity change per mm); nullopt if there is none.
  struct Edge
  {
    double offset_mm, strength;
  };
  std::optional<Edge> find(const Vec3& x, const Vec3& direction, double reach_mm,
                           EdgeKind kind) const;

private:
  SliceGeometry _geometry;
  std::vector<float> _smoothed;
};
} // namespace heart
