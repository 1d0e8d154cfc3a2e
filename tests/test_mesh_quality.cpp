// Q = 2 sqrt(6) r_in / l_max against closed forms.
#include "geometry/mesh_quality.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

TEST(MeshQuality, RegularTetrahedronIsOne)
{
  const double s = 1 / std::sqrt(2.0);
  const Tetrahedron t = {{{1, 0, -s}, {-1, 0, -s}, {0, 1, s}, {0, -1, s}}};
  EXPECT_NEAR(tetrahedron_quality(t), 1.0, 1e-14);
  // Invariant under scaling and translation.
  Tetrahedron u = t;
  for (auto& p : u)
    for (int i = 0; i < 3; ++i)
      p[i] = 7.5 * p[i] + 3.0;
  EXPECT_NEAR(tetrahedron_quality(u), 1.0, 1e-14);
}

TEST(MeshQuality, TrirectangularCornerMatchesClosedForm)
{
  // Corner of the unit cube: V = 1/6, faces 3 * 1/2 + sqrt(3)/2, l_max = sqrt(2).
  const Tetrahedron t = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const double r_in = 3 * (1.0 / 6) / (1.5 + std::sqrt(3.0) / 2);
  EXPECT_NEAR(tetrahedron_quality(t), 2 * std::sqrt(6.0) * r_in / std::sqrt(2.0), 1e-14);
}

TEST(MeshQuality, FlatTetrahedronIsZero)
{
  const Tetrahedron t = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};
  EXPECT_NEAR(tetrahedron_quality(t), 0.0, 1e-14);
}
