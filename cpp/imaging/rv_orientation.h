#pragma once
// The generic RV turned and tilted to the patient's RV blood pools before
// meshing (fit.rv_orientation_from_pools). An RV's crescent turns round the
// LV from base to apex: over the LV's anterior wall at the base, towards the
// outflow tract, and under its inferior wall at the apex. The tilt of the
// RV ellipsoids' long axis (Ellipsoid::tilt_deg) gives it that lean, a turn
// of the whole heart about the LV's long axis (which the LV, symmetric about
// it, does not see) places it round the LV, and the width (as
// imaging/rv_width's) sets where the free wall meets the LV.
#include "geometry/affine_map.h"
#include "geometry/ellipsoid.h"
#include "imaging/blood_pools.h"

namespace heart
{
struct RvOrientationFit
{
  double tangential_mm; ///< the RV endocardium's semi-axis along its own y
  /// The generic heart turned about its long axis (the generic z, from +x
  /// towards +y) by this angle.
  double turn_deg;
  double tilt_deg; ///< the RV ellipsoids' tilt (Ellipsoid::tilt_deg)
  /// The mean distance (mm) from the edge of the RV pools (cuts_lv_cavity) to
  /// the model's RV cavity, with the generic shape and the fitted one.
  double misfit_generic_mm, misfit_mm;
  bool width_at_bound; ///< the least misfit reaches half or one and a half times the generic width
  bool turn_at_bound, tilt_at_bound; ///< ... or the largest turn or tilt tried
};

/// The largest turn and tilt (deg, either way) the fit tries.
constexpr double largest_rv_turn_deg = 30, largest_rv_tilt_deg = 45;

/// The RV endocardium's semi-axis along its own y (within half and one and a
/// half times `rv_endo`'s), the heart's turn and the RV's tilt (to the
/// degree, up to largest_rv_turn_deg and largest_rv_tilt_deg either way)
/// that least misfit the RV pools of `phase` on the short-axis slices that
/// cut the LV cavity (cuts_lv_cavity): the mean distance from the pools'
/// edge (generic mm, placed by `placement`) to the boundary of the RV cavity
/// (inside `rv_endo` so reshaped, outside `lv_epi`; to first order in each
/// surface's distance). A grid search, then a finer one about its best. A
/// ComputationError when those slices show no RV pool.
RvOrientationFit fit_rv_orientation(const CineExamination& exam, const BloodPools& pools,
                                    int phase, const AffineMap& placement,
                                    const Ellipsoid& rv_endo, const Ellipsoid& lv_epi);
} // namespace heart
