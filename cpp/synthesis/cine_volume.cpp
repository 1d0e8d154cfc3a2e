#include "synthesis/cine_volume.h"
#include "imaging/cine_contrast.h"
#include "synthesis/slice_rasteriser.h"

#include <cmath>

namespace heart
{
VolumeImage cine_volume(const HeartShape& heart, double voxel_mm, double margin_mm)
{
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Tetrahedron& t : heart.cells)
    for (const Vec3& x : t)
      for (int d = 0; d < 3; ++d)
        lo[d] = std::min(lo[d], x[d]), hi[d] = std::max(hi[d], x[d]);
  VolumeImage image;
  image.spacing = voxel_mm;
  for (int d = 0; d < 3; ++d)
  {
    image.origin[d] = lo[d] - margin_mm;
    image.size[d] = static_cast<int>(std::ceil((hi[d] - lo[d] + 2 * margin_mm) / voxel_mm)) + 1;
  }
  const std::size_t plane = static_cast<std::size_t>(image.size[0]) * image.size[1];
  image.values.resize(plane * image.size[2]);
  image.heart.resize(plane * image.size[2]);
  // Each grid plane is a slice as thick as a voxel.
  SliceGeometry g;
  g.row = {1, 0, 0}, g.column = {0, 1, 0}, g.normal = {0, 0, 1};
  g.spacing = {voxel_mm, voxel_mm};
  g.size = {image.size[0], image.size[1]};
  g.thickness = voxel_mm;
  for (int k = 0; k < image.size[2]; ++k)
  {
    g.origin = image.origin + Vec3{0, 0, k * voxel_mm};
    const SliceContents c = rasterise(heart, g, 2, [](const Vec3&) { return 0.0; });
    for (std::size_t p = 0; p < plane; ++p)
    {
      image.values[k * plane + p]
          = static_cast<float>(CineContrast::signal(VoxelFractions::of(c.blood[p], c.myocardium[p])));
      image.heart[k * plane + p] = c.blood[p] > 0 || c.myocardium[p] > 0;
    }
  }
  return image;
}
} // namespace heart
