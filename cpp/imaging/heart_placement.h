#pragma once
// The affine map that places, orients and scales the generic heart in the
// patient's images (paper section 4.2), from the end-diastolic blood pools
// of the short-axis stack:
// - the long axis is the stack's normal, through the LV pools' centroid;
// - the apex and the base are the medians of the LV pool's lowest and
//   highest points on the long-axis slices (each moved to the steepest change
//   of intensity beyond it), the base held between the most basal short-axis
//   LV pool and one slice spacing above it;
// - the radius is that of the ellipsoid whose sections best fit the pools'
//   areas, A(h) = pi r^2 (1 - ((h - h0) / c)^2);
// - the generic +x (towards the RV) turns to the RV pools' side.
#include "geometry/affine_map.h"
#include "imaging/blood_pools.h"

namespace heart
{
/// What the generic LV cavity is: an ellipsoid of revolution about z centred
/// at the origin, cut at z = base_z (mm).
struct GenericCavity
{
  double radius, half_length, base_z;
};

struct HeartPlacement
{
  AffineMap map; ///< generic (mm) to patient (mm)
  /// The fitted patient LV cavity: centre on the axis, unit long axis (apex to
  /// base), unit direction towards the RV, radius and long semi-axis (mm).
  Vec3 centre, long_axis, rv_direction;
  double radius, half_length;
  /// RMS misfit (mm^2) of the ellipsoid's section areas to the pools'.
  double area_rms_mm2;
};

/// The placement from the pools of `phase` (the end-diastolic one), the
/// long-axis pools' ends moved to the steepest change of intensity within
/// `edge_window_mm` beyond them. An InputError when fewer than three
/// short-axis slices show an LV pool, none an RV pool, or no long-axis slice
/// the LV.
HeartPlacement place_heart(const CineExamination& exam, const BloodPools& pools, int phase,
                           const GenericCavity& generic, double edge_window_mm);
/// The placement of the generic heart turned first about its long axis (the
/// generic z, from +x towards +y) by `turn_deg`: the LV, symmetric about
/// that axis, is placed as before, the RV turned round it.
HeartPlacement turned(const HeartPlacement& placement, double turn_deg);
/// The LV wall's thickness (mm) at `phase`: the median, over rays from each
/// short-axis LV pool's centroid every 10 degrees, of the distance from the
/// pool's edge to where the smoothed intensity leaves the wall's class (below
/// the dark level or above the blood's), the pool's edge moved to the
/// steepest change of intensity within `edge_window_mm` (SliceEdges::steepest). Rays
/// that find no wall end within 25 mm are left out; none at all is an
/// InputError.
double lv_wall_thickness(const CineExamination& exam, const BloodPools& pools, int phase,
                         double edge_window_mm);
} // namespace heart
