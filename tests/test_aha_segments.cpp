// AHA labels of chosen points, from the standard's layout (Cerqueira 2002).
#include "geometry/aha_segments.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
GenericAnatomy lv_with_anchor(double anchor_deg)
{
  Config c;
  c.set_text("geometry.kind", "lv");
  c.set_text("aha.anchor_deg", std::to_string(anchor_deg));
  return GenericAnatomy::from_config(c); // apex of the cavity at z = -65, base 15
}

/// A point at angle phi (deg) about z, at height z (mm).
std::array<double, 3> at(double phi_deg, double z)
{
  const double p = phi_deg * M_PI / 180;
  return {30 * std::cos(p), 30 * std::sin(p), z};
}
} // namespace

TEST(AhaSegments, LevelsAreThirdsAboveTheCavityApex)
{
  const GenericAnatomy g = lv_with_anchor(60);
  // From z = -65 to 15: thirds of 80/3 mm.
  EXPECT_EQ(aha_level(g, at(0, -70)), apex);
  EXPECT_EQ(aha_level(g, at(0, -64)), apical);
  EXPECT_EQ(aha_level(g, at(0, -65 + 80.0 / 3 - 0.1)), apical);
  EXPECT_EQ(aha_level(g, at(0, -65 + 80.0 / 3 + 0.1)), mid_ventricular);
  EXPECT_EQ(aha_level(g, at(0, -65 + 160.0 / 3 + 0.1)), basal);
  EXPECT_EQ(aha_segment(g, at(123, -70)), 17);
}

TEST(AhaSegments, BasalAndMidSectorsRunClockwiseFromTheAnteriorInsertion)
{
  const GenericAnatomy g = lv_with_anchor(60);
  // Centres of the six 60-degree sectors, anchor at 60 deg, septum at 0.
  const std::pair<double, int> basal[] = {{90, 1},  {30, 2},   {-30, 3},
                                          {-90, 4}, {-150, 5}, {150, 6}};
  for (auto [phi, segment] : basal)
  {
    EXPECT_EQ(aha_segment(g, at(phi, 10)), segment) << phi;
    EXPECT_EQ(aha_segment(g, at(phi, -20)), segment + 6) << phi;
  }
  EXPECT_EQ(aha_segment(g, at(60.5, 10)), 1);
  EXPECT_EQ(aha_segment(g, at(59.5, 10)), 2);
}

TEST(AhaSegments, ApicalSectorsAreCentredOnTheSeptum)
{
  const GenericAnatomy g = lv_with_anchor(60);
  const std::pair<double, int> apical_points[] = {{90, 13}, {0, 14}, {-90, 15}, {180, 16}};
  for (auto [phi, segment] : apical_points)
    EXPECT_EQ(aha_segment(g, at(phi, -50)), segment) << phi;
  // Septal sector: 45 degrees either side of the septal centre (0 deg).
  EXPECT_EQ(aha_segment(g, at(44, -50)), 14);
  EXPECT_EQ(aha_segment(g, at(46, -50)), 13);
  EXPECT_EQ(aha_segment(g, at(-44, -50)), 14);
  EXPECT_EQ(aha_segment(g, at(-46, -50)), 15);
}

TEST(AhaSegments, AnchorRotatesTheSectors)
{
  const GenericAnatomy g = lv_with_anchor(-30);
  EXPECT_EQ(aha_segment(g, at(0, 10)), 1);    // 30 deg past the anchor
  EXPECT_EQ(aha_segment(g, at(-60, 10)), 2);  // anteroseptal
  EXPECT_EQ(aha_segment(g, at(-90, -50)), 14); // septal centre at anchor - 60
}

TEST(AhaSegments, NeighboursAreTheBullsEyesBorders)
{
  // Written out from the standard's bull's-eye: the rings, basal over mid,
  // each mid segment with the apical ones it borders, the apical ring
  // around the cap.
  std::vector<std::pair<int, int>> expected = {
      {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {1, 6},             // basal ring
      {7, 8}, {8, 9}, {9, 10}, {10, 11}, {11, 12}, {7, 12},       // mid ring
      {13, 14}, {14, 15}, {15, 16}, {13, 16},                     // apical ring
      {1, 7}, {2, 8}, {3, 9}, {4, 10}, {5, 11}, {6, 12},          // basal-mid
      {7, 13}, {8, 13}, {8, 14}, {9, 14}, {9, 15}, {10, 15},      // mid-apical
      {11, 15}, {11, 16}, {12, 16}, {12, 13},
      {13, 17}, {14, 17}, {15, 17}, {16, 17}};                    // the cap
  for (auto& [a, b] : expected)
    if (a > b)
      std::swap(a, b);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(aha_neighbours(), expected);
}
