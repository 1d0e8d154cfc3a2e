#pragma once
// The edges of one image of a slice, as the deformable model searches them
// (paper section 4.4): along a direction in the plane, the nearest point where
// the smoothed intensity passes from one tissue class to the next (the level
// between two classes of the intensity mixture).
#include "imaging/cine_examination.h"
#include <optional>
#include <vector>

namespace heart
{
/// An image of a slice of geometry `g` smoothed by a Gaussian of `sigma_mm`
/// (mm along each of its axes, whatever the pixels' sides).
std::vector<float> smoothed(const SliceGeometry& g, const std::vector<float>& image,
                            double sigma_mm);

class SliceEdges
{
public:
  /// The phase's image smoothed by a Gaussian of `sigma_mm`.
  SliceEdges(const CineSlice& slice, int phase, double sigma_mm);
  /// `image`, on a slice of geometry `g`, smoothed by a Gaussian of `sigma_mm`.
  SliceEdges(const SliceGeometry& g, const std::vector<float>& image, double sigma_mm);

  const SliceGeometry& geometry() const { return _geometry; }

  /// Bilinear intensity at the projection of x on the plane; nullopt
  /// outside the image.
  std::optional<double> intensity(const Vec3& x) const;

  /// The signed distance (mm, along the unit in-plane `direction`) from x
  /// to the nearest point within `reach_mm` where the smoothed intensity
  /// crosses `level`, rising along `direction` if `rising`, else falling;
  /// nullopt if it does not within reach.
  std::optional<double> crossing(const Vec3& x, const Vec3& direction, double reach_mm,
                                 double level, bool rising) const;

  /// The offset (mm along `direction`) within `window_mm` of `around_mm`
  /// of the peak of the smoothed intensity's rise (or fall) that the point at
  /// `around_mm` lies on, climbed from there (not the window's steepest,
  /// which beside a thin wall is the other edge's): a blurred edge's own
  /// place, which a level between two classes of unequal spread misses
  /// towards the narrower one. `around_mm` where it neither rises nor falls.
  double steepest(const Vec3& x, const Vec3& direction, double around_mm, double window_mm,
                  bool rising) const;

private:
  SliceGeometry _geometry;
  std::vector<float> _smoothed;
};
} // namespace heart
