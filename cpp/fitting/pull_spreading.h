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

/// For each of `queries`, the mean of every rank's `pulls` with weights
/// exp(-r^2 / (2 spread_mm^2)) of their distance r, leaving out those
/// farther than three spreads and those whose normal is more than 60 degrees
/// from the query's (the other side of a thin cavity pulls the other way);
/// nullopt where no pull is left. Collective.
std::vector<std::optional<Vec3>> spread_pulls(const std::vector<SurfacePull>& pulls,
                                              const std::vector<SurfacePoint>& queries,
                                              double spread_mm, MPI_Comm comm);
} // namespace heart
