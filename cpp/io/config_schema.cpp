// The reference of every configuration key (printed by `heart config`).
//
// Geometry defaults: an adult human heart at a low (unloaded) pressure, LV
// cavity 114 ml, RV cavity 118 ml, LV wall 10 mm, RV wall 4 mm (normal adult
// CMR ranges: LV end-diastolic volume about 110-180 ml, RV slightly larger,
// LV wall 6-11 mm, RV wall 3-5 mm; Kawel-Boehm et al., J Cardiovasc Magn
// Reson 17:29, 2015). The RV epicardium meets the LV epicardium 68 degrees
// either side of the septal axis at mid-ventricle.
#include "io/config.h"

namespace heart
{
const std::vector<ConfigKey>& config_schema()
{
  static const std::vector<ConfigKey> schema = {
      {"geometry.kind", std::string("biv"), "",
       "generic anatomy: 'biv' (LV and RV ellipsoids) or 'lv' (LV alone)",
       {}, {}, false, {"biv", "lv"}},
      {"geometry.endo_short_mm", 25.0, "mm",
       "LV endocardium, short semi-axis (ellipsoid of revolution about z)",
       0.0, {}, true},
      {"geometry.endo_long_mm", 65.0, "mm",
       "LV endocardium, long semi-axis (apex at z = -endo_long_mm)", 0.0, {},
       true},
      {"geometry.epi_short_mm", 35.0, "mm", "LV epicardium, short semi-axis",
       0.0, {}, true},
      {"geometry.epi_long_mm", 75.0, "mm", "LV epicardium, long semi-axis",
       0.0, {}, true},
      {"geometry.base_z_mm", 15.0, "mm",
       "height of the basal cutting plane z = base_z_mm (ellipsoid centres at "
       "z = 0)"},
      {"geometry.rv_offset_mm", 30.0, "mm",
       "biv: distance of the RV ellipsoid centre from the LV axis, along +x "
       "(the septal direction)",
       0.0, {}, true},
      {"geometry.rv_endo_radial_mm", 40.0, "mm",
       "biv: RV endocardium, semi-axis along x (septum to free wall)", 0.0, {},
       true},
      {"geometry.rv_endo_tangential_mm", 34.0, "mm",
       "biv: RV endocardium, semi-axis along y (anterior-inferior)", 0.0, {},
       true},
      {"geometry.rv_endo_long_mm", 55.0, "mm",
       "biv: RV endocardium, long semi-axis along z", 0.0, {}, true},
      {"geometry.rv_epi_radial_mm", 44.0, "mm",
       "biv: RV epicardium, semi-axis along x", 0.0, {}, true},
      {"geometry.rv_epi_tangential_mm", 38.0, "mm",
       "biv: RV epicardium, semi-axis along y", 0.0, {}, true},
      {"geometry.rv_epi_long_mm", 58.0, "mm",
       "biv: RV epicardium, long semi-axis along z", 0.0, {}, true},
      {"mesh.size_mm", 3.7, "mm",
       "target edge length of the tetrahedra (3.7 mm: about 5,700 nodes and "
       "20,000 cells for the default biv)",
       0.3, 50.0},
      {"fibres.endo_deg", 70.0, "deg",
       "fibre elevation (helix) angle on the endocardium", -90.0, 90.0},
      {"fibres.epi_deg", -70.0, "deg",
       "fibre elevation (helix) angle on the epicardium", -90.0, 90.0},
      {"aha.anchor_deg", 60.0, "deg",
       "lv: angle about z, from +x towards +y, of the anterior RV insertion "
       "that anchors the AHA sectors (biv computes it from the RV geometry)",
       -180.0, 180.0},
  };
  return schema;
}
} // namespace heart
