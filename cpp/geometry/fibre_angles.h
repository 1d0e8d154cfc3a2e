#pragma once
// Measured fibre elevation: the angle of the fibre against the short-axis
// plane, signed positive for a right-handed helix about the long axis.
#include "geometry/heart_model.h"
#include <array>

namespace heart
{
/// Elevation (deg, in (-90, 90]) of fibre f at x, for a ventricle whose long
/// axis runs along z through `axis`: atan2(f . e_z, f . e_circ), with e_circ
/// counter-clockwise about +z.
double elevation_deg(const std::array<double, 3>& f,
                     const std::array<double, 3>& x,
                     const std::array<double, 3>& axis);

struct LayerElevation
{
  double endo, mid, epi; ///< deg
};

/// Mean elevation per transmural layer over the basal and mid-ventricular
/// cells, where the wall runs along the long axis. Each ventricle is measured
/// about its own axis.
LayerElevation mean_elevation_by_layer(const HeartModel& model,
                                       const GenericAnatomy& anatomy);
} // namespace heart
