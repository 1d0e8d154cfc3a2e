#pragma once
// The volumes of the generic anatomy's regions below the base, from its
// ellipsoids alone: the reference a mesh of it is measured against, where
// the RV's regions (an ellipsoid cut by another, maybe tilted) have no
// closed form.
#include "geometry/generic_anatomy.h"

namespace heart
{
struct AnatomyVolumes
{
  double lv_cavity; ///< inside the LV endocardium, mm^3
  double rv_cavity; ///< inside the RV endocardium, outside the LV epicardium
  double wall;      ///< inside an epicardium, outside both cavities
};

/// Exact along z (each ellipsoid holds an interval of a line, the roots of
/// a quadratic), by the midpoint rule over lines `h_mm` apart in x and y.
AnatomyVolumes anatomy_volumes(const GenericAnatomy& anatomy, double h_mm = 0.25);
} // namespace heart
