// The volumes of the generic anatomy's regions (geometry/anatomy_volumes)
// against the closed forms of the LV's truncated ellipsoids, and the RV's,
// which have none, against counting the points of a fine grid by which
// ellipsoids hold them (Ellipsoid::rho), untilted and tilted.
#include "geometry/anatomy_volumes.h"

#include <algorithm>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
GenericAnatomy anatomy(const std::vector<std::string>& overrides)
{
  return GenericAnatomy::from_config(Config::load(std::nullopt, overrides));
}

/// The RV cavity and the wall (mm^3) by the midpoint rule on a grid of
/// `h_mm` cubes, each point placed by the ellipsoids that hold it.
std::pair<double, double> rv_cavity_and_wall_by_points(const GenericAnatomy& g, double h_mm)
{
  double reach = 0; // every ellipsoid inside the cube of this half-side about the origin
  for (const Ellipsoid* e : {&g.lv_epi, &*g.rv_epi})
    for (int i = 0; i < 3; ++i)
      reach = std::max(reach, std::abs(e->centre[i]) + *std::ranges::max_element(e->semi_axes));
  const int n = static_cast<int>(std::ceil(2 * reach / h_mm));
  double cavity = 0, wall = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
      {
        const std::array<double, 3> x
            = {-reach + (i + 0.5) * h_mm, -reach + (j + 0.5) * h_mm, -reach + (k + 0.5) * h_mm};
        if (x[2] >= g.base_z)
          continue;
        const bool in_lv_cavity = g.lv_endo.rho(x) < 1,
                   in_rv_cavity = g.rv_endo->rho(x) < 1 and g.lv_epi.rho(x) >= 1;
        cavity += in_rv_cavity;
        wall += (g.lv_epi.rho(x) < 1 or g.rv_epi->rho(x) < 1) and !in_lv_cavity
                and !in_rv_cavity;
      }
  return {cavity * h_mm * h_mm * h_mm, wall * h_mm * h_mm * h_mm};
}
} // namespace

TEST(AnatomyVolumes, LvCavityAndWallAreTheTruncatedEllipsoids)
{
  // The midpoint rule errs most where the lines graze an ellipsoid: 3e-5
  // at the default 0.25 mm (measured; 1e-3 at 1 mm).
  const GenericAnatomy lv = anatomy({"geometry.kind=lv"});
  const AnatomyVolumes v = anatomy_volumes(lv);
  EXPECT_NEAR(v.lv_cavity / lv.lv_cavity_volume(), 1, 1e-4);
  EXPECT_NEAR(v.wall / lv.lv_wall_volume(), 1, 1e-4);
  EXPECT_EQ(v.rv_cavity, 0);
  // With an RV beside it, the LV cavity is the same.
  const GenericAnatomy biv = anatomy({});
  EXPECT_NEAR(anatomy_volumes(biv).lv_cavity / biv.lv_cavity_volume(), 1, 1e-4);
}

TEST(AnatomyVolumes, RvCavityAndWallAreThePointsTheEllipsoidsHold)
{
  // The points' count errs by about 1e-4 at 0.5 mm (measured: 1.2e-4 less at 0.25).
  for (const char* tilt : {"0", "25"})
  {
    const GenericAnatomy g = anatomy({std::string("geometry.rv_tilt_deg=") + tilt});
    const AnatomyVolumes v = anatomy_volumes(g);
    const auto [rv_cavity, wall] = rv_cavity_and_wall_by_points(g, 0.5);
    EXPECT_NEAR(v.rv_cavity / rv_cavity, 1, 5e-4) << "tilt " << tilt;
    EXPECT_NEAR(v.wall / wall, 1, 5e-4) << "tilt " << tilt;
  }
}
