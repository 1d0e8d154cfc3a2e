// The affine refinement against a known affine: the generic heart moved by
// a small affine map (a few mm, a few degrees, a few % of scale) is imaged
// as the shared examination's sparse stack (synthesis/synthetic_mri.h), the
// unmoved heart's image registered to those slices, and the map found
// compared with the known one where the heart is.
#include "geometry/heart_model.h"
#include "imaging/affine_registration.h"
#include "io/config.h"
#include "synthesis/cine_volume.h"
#include "synthesis/model_motion.h"
#include "synthesis/synthetic_mri.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
/// About `centre`: scales of 4 %, -3 % and 2 % along the generic axes, then
/// a rotation by 4 degrees about (1, -1, 2), then a shift of (2.5, -2, 3) mm.
AffineMap known_map(const Vec3& centre)
{
  const Vec3 k = normalised({1, -1, 2});
  const double c = std::cos(4 * M_PI / 180), s = std::sin(4 * M_PI / 180);
  const std::array<double, 3> scales = {1.04, 0.97, 1.02};
  AffineMap m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      // Rodrigues: c I + s [k]x + (1 - c) k k^T, times the scale of column j.
      const double cross_ij = i == j ? 0 : ((j == (i + 1) % 3) ? -k[(i + 2) % 3] : k[(i + 1) % 3]);
      m.matrix[i][j] = scales[j] * ((i == j ? c : 0) + s * cross_ij + (1 - c) * k[i] * k[j]);
    }
  m.offset = centre + Vec3{2.5, -2, 3} - m.linear(centre);
  return m;
}
} // namespace

TEST(AffineRegistration, RecoversAKnownAffineFromTheSparseStack)
{
  const Config config = Config::load(std::nullopt, {});
  HeartModel model
      = build_heart_model(MPI_COMM_WORLD, GenericAnatomy::from_config(config), 8, 60, -60);
  model.mesh->topology_mutable().create_connectivity(2, 3);
  const MeshMotion generic = model_motion(model);
  Vec3 centre{0, 0, 0};
  for (const Vec3& x : generic.nodes)
    centre = centre + (1.0 / generic.nodes.size()) * x;
  const AffineMap known = known_map(centre);

  const MeshMotion moved = carried(generic, known);
  const SyntheticMriOptions options = SyntheticMriOptions::from_config(config);
  const SyntheticMri mri = image_beat({heart_shape(moved, 0, 0)}, {0.0},
                                      plan_slices(heart_frame(moved), options), options,
                                      MPI_COMM_WORLD);
  const VolumeImage image = cine_volume(heart_shape(generic, 0, 0), 1.5, 15);
  const HeartFrame frame = heart_frame(generic);
  const AffineRegistration found = register_affine(
      image, mri.cine, 0, {centre, frame.base_point, frame.base_normal}, {100, 1.0, 2.0, 5.0});

  EXPECT_LT(found.metric_after, found.metric_before);
  // Every node of the heart where the known map puts it, to half of the
  // 1.4 mm pixel on average, one and a half at most (from up to 7 mm away).
  // Not closer: six slices 17.5 mm apart and three long-axis ones leave the
  // correlation flat along some of the twelve parameters (registered from
  // the truth itself, the heart moves 0.7 mm for a 0.1 % better metric).
  double mean = 0, largest = 0, start = 0;
  for (const Vec3& x : generic.nodes)
  {
    const double e = norm(found.map(x) - known(x));
    mean += e / generic.nodes.size();
    largest = std::max(largest, e);
    start = std::max(start, norm(x - known(x)));
  }
  EXPECT_GT(start, 5.0);
  EXPECT_LT(mean, 0.5 * options.pixel_mm);
  EXPECT_LT(largest, 1.5 * options.pixel_mm) << "mean " << mean << " mm";
}
