// The common translation of the slices' breath-hold shifts, against the
// translation that made them.
#include "fitting/breath_holds.h"

#include <gtest/gtest.h>

using namespace heart;

namespace
{
Vec3 in_plane(const Vec3& t, const Vec3& n) { return t - dot(t, n) * n; }

/// A short-axis stack (normal z) and three long-axis slices across it.
const std::vector<Vec3> crossing = {
    {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, normalised({1, 1, 0}), {0, 1, 0}};
} // namespace

TEST(BreathHolds, CrossingSlicesGiveTheHeartsTranslation)
{
  const Vec3 T = {1.5, -2.0, 0.7};
  std::vector<std::optional<Vec3>> shifts;
  for (const Vec3& n : crossing)
    shifts.emplace_back(in_plane(T, n));
  const Vec3 found = common_translation(shifts, crossing);
  EXPECT_LT(norm(found - T), 1e-12);
}

TEST(BreathHolds, TheTranslationLeavesResidualsOfNoCommonPart)
{
  // Each slice's own breath-hold besides the heart's translation: the
  // translation found is the least-squares one, sum P_k (t_k - T) = 0.
  const Vec3 T = {1.5, -2.0, 0.7};
  const std::vector<Vec3> own = {{0.3, -0.2, 0}, {-0.5, 0.1, 0}, {0, 0.4, 0}, {0.2, 0.2, 0},
                                 {0, 0.3, -0.6}, {0.1, -0.1, 0.5}, {0.4, 0, 0.2}};
  std::vector<std::optional<Vec3>> shifts;
  for (std::size_t k = 0; k < crossing.size(); ++k)
    shifts.emplace_back(in_plane(T + own[k], crossing[k]));
  const Vec3 found = common_translation(shifts, crossing);
  Vec3 gradient = {0, 0, 0};
  for (std::size_t k = 0; k < crossing.size(); ++k)
    gradient = gradient + in_plane(*shifts[k] - found, crossing[k]);
  EXPECT_LT(norm(gradient), 1e-12);
  EXPECT_GT(norm(found - T), 0.01); // the slices' own shifts do move it
}

TEST(BreathHolds, AStackAloneGivesItsMeanShiftInItsPlane)
{
  const Vec3 z = {0, 0, 1};
  const std::vector<Vec3> stack(4, z);
  const std::vector<std::optional<Vec3>> shifts
      = {Vec3{1, 0, 0}, Vec3{0, 2, 0}, std::nullopt, Vec3{2, 1, 0}};
  const Vec3 found = common_translation(shifts, stack);
  EXPECT_LT(norm(found - Vec3{1, 1, 0}), 1e-15);
}

TEST(BreathHolds, FewerThanThreeShiftsExplainNoTranslation)
{
  const std::vector<std::optional<Vec3>> shifts
      = {Vec3{1, 0, 0}, std::nullopt, std::nullopt, std::nullopt, Vec3{0, 1, 1}, std::nullopt,
         std::nullopt};
  EXPECT_EQ(common_translation(shifts, crossing), (Vec3{0, 0, 0}));
}
