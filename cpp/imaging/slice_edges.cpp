#include "imaging/slice_edges.h"
#include "imaging/bilinear.h"
#include "imaging/itk_images.h"

#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <cmath>

namespace heart
{
using namespace itk_images;

SliceEdges::SliceEdges(const CineSlice& slice, int phase, double sigma_mm)
    : _geometry(slice.geometry)
{
  auto filter = itk::SmoothingRecursiveGaussianImageFilter<FloatImage, FloatImage>::New();
  auto image = make<FloatImage>(_geometry.size, slice.frames[phase]);
  FloatImage::SpacingType spacing;
  spacing[0] = _geometry.spacing[0], spacing[1] = _geometry.spacing[1];
  image->SetSpacing(spacing);
  filter->SetInput(image);
  filter->SetSigma(sigma_mm);
  filter->Update();
  _smoothed = pixels<float>(*filter->GetOutput());
}

std::optional<double> SliceEdges::intensity(const Vec3& x) const
{
  const auto p = _geometry.pixel(x);
  return bilinear(_smoothed, _geometry.size, p[0], p[1]);
}

std::optional<double> SliceEdges::crossing(const Vec3& x, const Vec3& direction, double reach_mm,
                                           double level, bool rising) const
{
  // Quarter-pixel steps outwards from x, either way, the nearer side first.
  const double step = 0.25 * std::min(_geometry.spacing[0], _geometry.spacing[1]);
  for (double s = 0; s <= reach_mm; s += step)
    for (const double offset : {s, -s})
    {
      const auto before = intensity(x + (offset - step / 2) * direction);
      const auto after = intensity(x + (offset + step / 2) * direction);
      if (before && after && (rising ? *before < level && *after >= level
                                     : *before >= level && *after < level))
        return offset;
    }
  return std::nullopt;
}

double SliceEdges::steepest(const Vec3& x, const Vec3& direction, double around_mm,
                            double window_mm, bool rising) const
{
  const double step = 0.25 * std::min(_geometry.spacing[0], _geometry.spacing[1]);
  double best = around_mm, steepest = 0;
  for (double offset = around_mm - window_mm; offset <= around_mm + window_mm; offset += step)
  {
    const auto before = intensity(x + (offset - step / 2) * direction);
    const auto after = intensity(x + (offset + step / 2) * direction);
    if (!before || !after)
      continue;
    const double change = (rising ? 1 : -1) * (*after - *before);
    if (change > steepest)
      steepest = change, best = offset;
  }
  return best;
}
} // namespace heart
