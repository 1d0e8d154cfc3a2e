#include "imaging/lv_cavity_image.h"

#include <stdexcept>

namespace heart
{
std::vector<float> lv_cavity_image(const SliceGeometry& g, const std::vector<float>& image,
                                   const std::vector<std::uint8_t>& labels,
                                   const IntensityMixture& classes)
{
  const std::size_t pixels = static_cast<std::size_t>(g.size[0]) * g.size[1];
  if (image.size() != pixels or labels.size() != pixels)
    throw std::logic_error("lv_cavity_image: the image, its labels and its geometry differ in size");
  std::vector<float> cavity = image;
  for (std::size_t k = 0; k < pixels; ++k)
    if (labels[k] == lv_pool and cavity[k] < classes.blood_threshold)
      cavity[k] = static_cast<float>(classes.mean[blood_class]);
  return cavity;
}
} // namespace heart
