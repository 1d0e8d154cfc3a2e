#pragma once
// The generic anatomy of the paper's section 3: LV (and RV) truncated
// ellipsoids, cut by the basal plane z = base_z. Lengths in mm.
#include "geometry/ellipsoid.h"
#include "io/config.h"
#include <optional>

namespace heart
{
struct GenericAnatomy
{
  Ellipsoid lv_endo, lv_epi;
  std::optional<Ellipsoid> rv_endo, rv_epi; ///< absent for kind = "lv"
  double base_z;
  double anchor_deg; ///< angle about z of the anterior RV insertion

  /// Reads and checks the [geometry] and [aha] keys; an inconsistent shape
  /// (endocardium not inside epicardium, base outside the cavity, RV not
  /// against the septum) is an InputError naming the keys.
  static GenericAnatomy from_config(const Config& config);

  bool biventricular() const { return rv_endo.has_value(); }

  /// z of the LV endocardial apex: the apical cap (AHA 17) lies below it.
  double lv_apex_z() const { return -lv_endo.semi_axes[2]; }

  /// Closed-form volumes (mm^3) of the truncated LV cavity and LV wall.
  double lv_cavity_volume() const { return lv_endo.volume_below(base_z); }
  double lv_wall_volume() const
  {
    return lv_epi.volume_below(base_z) - lv_endo.volume_below(base_z);
  }
};

/// Angle (deg, about z from +x towards +y) at which the RV epicardium meets
/// the LV epicardium on the anterior side, in the plane z.
double anterior_insertion_deg(const Ellipsoid& lv_epi, const Ellipsoid& rv_epi,
                              double z);
} // namespace heart
