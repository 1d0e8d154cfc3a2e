#include "geometry/generic_anatomy.h"

#include <fmt/format.h>

namespace heart
{
namespace
{
void require(bool ok, const std::string& message)
{
  if (!ok)
    throw InputError("geometry: " + message);
}
} // namespace

double anterior_insertion_deg(const Ellipsoid& lv_epi, const Ellipsoid& rv_epi,
                              double z)
{
  // Walk the LV epicardial circle from the septal axis (inside the RV
  // epicardium) towards the lateral side; the first exit from the RV
  // epicardium is the insertion. Bisection refines it.
  const double r = lv_epi.semi_axes[0]
                   * std::sqrt(1 - z * z / (lv_epi.semi_axes[2] * lv_epi.semi_axes[2]));
  const auto outside = [&](double phi)
  { return rv_epi.rho({r * std::cos(phi), r * std::sin(phi), z}) > 1; };
  if (outside(0))
    throw InputError("geometry: the RV does not meet the LV at mid-ventricle "
                     "(check geometry.rv_offset_mm and the RV semi-axes)");
  const int n = 720;
  for (int i = 1; i <= n; ++i)
  {
    double hi = M_PI * i / n;
    if (outside(hi))
    {
      double lo = M_PI * (i - 1) / n;
      for (int k = 0; k < 60; ++k)
      {
        const double mid = 0.5 * (lo + hi);
        (outside(mid) ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi) * 180 / M_PI;
    }
  }
  throw InputError("geometry: the RV epicardium encloses the LV at "
                   "mid-ventricle; there is no RV insertion");
}

GenericAnatomy GenericAnatomy::from_config(const Config& c)
{
  GenericAnatomy g;
  const double es = c.real("geometry.endo_short_mm"),
               el = c.real("geometry.endo_long_mm"),
               ps = c.real("geometry.epi_short_mm"),
               pl = c.real("geometry.epi_long_mm");
  g.base_z = c.real("geometry.base_z_mm");
  require(es < ps, fmt::format("endo_short_mm ({}) must be less than "
                               "epi_short_mm ({}): the endocardium lies inside "
                               "the epicardium",
                               es, ps));
  require(el < pl, fmt::format("endo_long_mm ({}) must be less than "
                               "epi_long_mm ({})",
                               el, pl));
  require(g.base_z > -el and g.base_z < el,
          fmt::format("base_z_mm ({}) must cut the LV cavity: it must lie in "
                      "(-endo_long_mm, endo_long_mm) = ({}, {})",
                      g.base_z, -el, el));
  g.lv_endo = {{0, 0, 0}, {es, es, el}};
  g.lv_epi = {{0, 0, 0}, {ps, ps, pl}};
  g.anchor_deg = c.real("aha.anchor_deg");

  if (c.string("geometry.kind") == "biv")
  {
    const double off = c.real("geometry.rv_offset_mm");
    const std::array<double, 3> endo = {c.real("geometry.rv_endo_radial_mm"),
                                        c.real("geometry.rv_endo_tangential_mm"),
                                        c.real("geometry.rv_endo_long_mm")};
    const std::array<double, 3> epi = {c.real("geometry.rv_epi_radial_mm"),
                                       c.real("geometry.rv_epi_tangential_mm"),
                                       c.real("geometry.rv_epi_long_mm")};
    const char* axis[] = {"radial", "tangential", "long"};
    for (int i = 0; i < 3; ++i)
      require(endo[i] < epi[i],
              fmt::format("rv_endo_{0}_mm ({1}) must be less than "
                          "rv_epi_{0}_mm ({2})",
                          axis[i], endo[i], epi[i]));
    require(off + endo[0] > ps,
            "the RV cavity must reach beyond the LV epicardium: "
            "rv_offset_mm + rv_endo_radial_mm > epi_short_mm");
    require(off - epi[0] > -ps,
            "the RV epicardium must not reach beyond the LV lateral wall: "
            "rv_offset_mm - rv_epi_radial_mm > -epi_short_mm");
    require(g.base_z < endo[2], "base_z_mm must cut the RV cavity: it must "
                                "be less than rv_endo_long_mm");
    const double tilt = c.real("geometry.rv_tilt_deg");
    g.rv_endo = Ellipsoid{{off, 0, 0}, endo, tilt};
    g.rv_epi = Ellipsoid{{off, 0, 0}, epi, tilt};
    const double mid_z = g.lv_apex_z() + 0.5 * (g.base_z - g.lv_apex_z());
    g.anchor_deg = anterior_insertion_deg(g.lv_epi, *g.rv_epi, mid_z);
  }
  return g;
}
} // namespace heart
