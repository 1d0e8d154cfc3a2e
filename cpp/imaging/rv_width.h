#pragma once
// The generic RV cavity made as wide as the patient's RV blood pools before
// meshing, as the LV wall is made as thick as the images show it. The
// placement scales the generic heart by the LV; the RV's width across the
// septum (the RV endocardium's semi-axis along its own y) sets where the
// RV free wall meets the LV, and with it which part of the epicardium is the
// LV's. Fitting the RV's other semi-axes or offset as well traded one
// surface against another on the shared examination (whose RV reaches above
// the LV's base, which the generic anatomy cannot) and made slivers; its
// turn and tilt are imaging/rv_orientation's.
#include "geometry/affine_map.h"
#include "geometry/ellipsoid.h"
#include "imaging/blood_pools.h"

namespace heart
{
struct RvWidthFit
{
  double tangential_mm; ///< the RV endocardium's semi-axis along its own y
  /// The area (mm^2) where the model's RV sections and the pools disagree,
  /// summed over the short-axis slices, with the generic width and the fitted one.
  double misfit_generic_mm2, misfit_mm2;
  bool at_bound; ///< the least misfit reaches half or one and a half times the generic width
};

/// The RV endocardium's semi-axis along its y, within half and one and a half
/// times `rv_endo`'s, that minimises the area of disagreement between the RV
/// pools of `phase` and the sections of the RV cavity (inside `rv_endo`,
/// outside `lv_epi`; generic mm) placed by `placement`, at the pixels'
/// centres, on the short-axis slices that cut the LV cavity (cuts_lv_cavity). Exact: each pixel enters the cavity at a width of
/// its own, so one sweep over those widths finds the least misfit.
RvWidthFit fit_rv_width(const CineExamination& exam, const BloodPools& pools, int phase,
                        const AffineMap& placement, const Ellipsoid& rv_endo,
                        const Ellipsoid& lv_epi);
} // namespace heart
