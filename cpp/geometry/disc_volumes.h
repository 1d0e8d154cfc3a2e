#pragma once
// A cavity's volume as cardiac MRI reports it (disc summation, the clinical
// "Simpson's rule"): the areas of its sections on the short-axis slices,
// each slice counted only where the cavity's section is closed (the slice
// wholly in the ventricle, not cut by its base), times the slices' spacing.
// Analysts count a basal slice by a like rule, so that these volumes and the
// ejection fractions from them compare with theirs, where the mesh's own
// volume (cavity_volumes) also holds the cavity between the last counted
// slice and the base.
#include "geometry/surface_triangles.h"
#include <optional>
#include <vector>

namespace heart
{
/// A plane: a point on it and its unit normal.
struct Plane
{
  Vec3 point, normal;
};

/// The area (mm^2) the section of `surface` by `plane` encloses, when every
/// piece of the section closes into a polygon (the sum of their areas); none
/// when a piece ends on an open edge of the surface.
std::optional<double> closed_section_area(const std::vector<Triangle>& surface, const Plane& plane);

/// The sum over the planes (parallel, evenly spaced, in order along the
/// first's normal; two at least) of the closed sections' areas times the
/// planes' spacing (mm^3).
double disc_volume(const std::vector<Triangle>& surface, const std::vector<Plane>& planes);
} // namespace heart
