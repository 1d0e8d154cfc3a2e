#pragma once
// The image's pulls on a surface spread into its gaps. Edges are found only
// where a surface crosses a slice, so that the pulls load bands a few
// millimetres wide, 17 mm apart on a cine stack: the elastic model resists
// such a load as a local bend and leaves the surface between the slices
// nearly where it was (a fitted LV cavity 4 % small on a synthetic stack).
// A node without a pull of its own takes the Gaussian-weighted mean of the
// pulls around it instead: between two slices the surface moves as the
// slices on either side ask.
#include "geometry/vec3.h"

#include <mpi.h>
#include <optional>
#include <unordered_map>
#include <vector>

namespace heart
{
/// A node of a surface: its place (mm) and its unit outward normal.
struct SurfacePoint
{
  Vec3 at, normal;
};

/// A pull (any unit) on a node of a surface.
struct SurfacePull
{
  SurfacePoint point;
  Vec3 pull;
};

/// Means of pulls with weights exp(-r^2 / (2 spread^2)) of their distance r,
/// those farther than three spreads left out (a weight below 1.1 %). The
/// pulls are binned in cubes of three spreads, so that a mean visits the 27
/// cubes around its place.
class GaussianMean
{
public:
  GaussianMean(std::vector<SurfacePull> pulls, double spread_mm);

  /// The mean at `at` of the pulls within reach; nullopt where there is none.
  std::optional<Vec3> at(const Vec3& at) const;

  /// The same, leaving out the pulls whose normal is more than 60 degrees
  /// from `q`'s (the other side of a thin cavity pulls the other way).
  std::optional<Vec3> facing(const SurfacePoint& q) const;

private:
  template <typename Admit>
  std::optional<Vec3> mean(const Vec3& at, Admit&& admit) const;
  std::array<long, 3> cube(const Vec3& x) const;

  std::vector<SurfacePull> _pulls;
  double _reach, _two_variances;
  std::unordered_map<long, std::vector<std::size_t>> _cubes; ///< pulls per cube
};

/// For each of `queries`, GaussianMean::facing over every rank's `pulls`.
/// Collective.
std::vector<std::optional<Vec3>> spread_pulls(const std::vector<SurfacePull>& pulls,
                                              const std::vector<SurfacePoint>& queries,
                                              double spread_mm, MPI_Comm comm);
} // namespace heart
