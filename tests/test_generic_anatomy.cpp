// Closed forms of the generic anatomy and the checks on its parameters.
#include "geometry/generic_anatomy.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
std::string error_of(const std::vector<std::string>& overrides)
{
  try
  {
    GenericAnatomy::from_config(Config::load(std::nullopt, overrides));
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(GenericAnatomy, TruncatedEllipsoidVolumeMatchesQuadrature)
{
  const Ellipsoid e{{0, 0, 0}, {25, 30, 65}};
  EXPECT_NEAR(e.volume_below(65), 4.0 / 3 * M_PI * 25 * 30 * 65, 1e-9);
  EXPECT_NEAR(e.volume_below(0), 2.0 / 3 * M_PI * 25 * 30 * 65, 1e-9);
  // Midpoint rule over elliptic slices, pi a b (1 - z^2/c^2).
  const double h = 15;
  const int n = 200000;
  double v = 0;
  for (int i = 0; i < n; ++i)
  {
    const double z = -65 + (h + 65) * (i + 0.5) / n;
    v += M_PI * 25 * 30 * (1 - z * z / (65.0 * 65)) * (h + 65) / n;
  }
  EXPECT_NEAR(e.volume_below(h) / v, 1.0, 1e-9);
}

TEST(GenericAnatomy, TiltedEllipsoidHasItsPolesOnTheTurnedAxis)
{
  // Tilted by t about x, the long axis is (0, sin t, cos t): the poles lie
  // at c +- 65 (0, sin t, cos t), the ends of the y axis at c +- 30 (0, cos
  // t, -sin t), and the untilted poles outside.
  const double t = 30 * M_PI / 180;
  const Ellipsoid e{{5, -3, 2}, {25, 30, 65}, 30};
  for (double sign : {-1.0, 1.0})
  {
    EXPECT_NEAR(e.rho({5, -3 + sign * 65 * std::sin(t), 2 + sign * 65 * std::cos(t)}), 1, 1e-12);
    EXPECT_NEAR(e.rho({5, -3 + sign * 30 * std::cos(t), 2 - sign * 30 * std::sin(t)}), 1, 1e-12);
    EXPECT_NEAR(e.rho({5 + sign * 25, -3, 2}), 1, 1e-12);
    EXPECT_GT(e.rho({5, -3, 2 + sign * 65}), 1.1);
  }
}

TEST(GenericAnatomy, InsertionAngleOfTwoCirclesIsTheClosedForm)
{
  // Spheres of radius R (LV) and rho (RV, centre at distance d): in z = 0 the
  // circles cross at x = (R^2 - rho^2 + d^2) / (2 d).
  const double R = 35, rho = 30, d = 40;
  const Ellipsoid lv{{0, 0, 0}, {R, R, R}}, rv{{d, 0, 0}, {rho, rho, rho}};
  const double expected = std::acos((R * R - rho * rho + d * d) / (2 * d) / R) * 180 / M_PI;
  EXPECT_NEAR(anterior_insertion_deg(lv, rv, 0), expected, 1e-9);
}

TEST(GenericAnatomy, DefaultIsAnAdultBiventricularHeart)
{
  const GenericAnatomy g = GenericAnatomy::from_config(Config());
  ASSERT_TRUE(g.biventricular());
  const double ml = 1e-3; // per mm^3
  EXPECT_GT(g.lv_cavity_volume() * ml, 100);
  EXPECT_LT(g.lv_cavity_volume() * ml, 150);
  EXPECT_NEAR(g.lv_epi.semi_axes[0] - g.lv_endo.semi_axes[0], 10, 1e-12); // LV wall
  for (int i = 0; i < 2; ++i) // RV free wall, 3-5 mm
  {
    const double wall = g.rv_epi->semi_axes[i] - g.rv_endo->semi_axes[i];
    EXPECT_GE(wall, 3);
    EXPECT_LE(wall, 5);
  }
  EXPECT_GT(g.anchor_deg, 30);
  EXPECT_LT(g.anchor_deg, 90);
}

TEST(GenericAnatomy, InconsistentShapesAreErrorsNamingTheKeys)
{
  EXPECT_NE(error_of({"geometry.endo_short_mm=36"}).find("endo_short_mm"), std::string::npos);
  EXPECT_NE(error_of({"geometry.endo_long_mm=80"}).find("endo_long_mm"), std::string::npos);
  EXPECT_NE(error_of({"geometry.base_z_mm=70"}).find("base_z_mm"), std::string::npos);
  EXPECT_NE(error_of({"geometry.base_z_mm=-70"}).find("base_z_mm"), std::string::npos);
  EXPECT_NE(error_of({"geometry.rv_endo_radial_mm=45"}).find("rv_endo_radial_mm"),
            std::string::npos);
  // The RV detached from the LV.
  EXPECT_NE(error_of({"geometry.rv_offset_mm=90"}).find("rv_offset_mm"), std::string::npos);
  EXPECT_EQ(error_of({"geometry.kind=lv", "geometry.rv_offset_mm=90"}), ""); // RV unused
}
