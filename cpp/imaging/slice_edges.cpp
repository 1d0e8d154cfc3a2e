#include "imaging/slice_edges.h"
#include "imaging/bilinear.h"
#include "imaging/itk_images.h"

#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace heart
{
using namespace itk_images;

std::vector<float> smoothed(const SliceGeometry& g, const std::vector<float>& image,
                            double sigma_mm)
{
  auto filter = itk::SmoothingRecursiveGaussianImageFilter<FloatImage, FloatImage>::New();
  auto input = make<FloatImage>(g.size, image);
  FloatImage::SpacingType spacing;
  spacing[0] = g.spacing[0], spacing[1] = g.spacing[1];
  input->SetSpacing(spacing);
  filter->SetInput(input);
  filter->SetSigma(sigma_mm);
  filter->Update();
  return pixels<float>(*filter->GetOutput());
}

SliceEdges::SliceEdges(const CineSlice& slice, int phase, double sigma_mm)
    : SliceEdges(slice.geometry, slice.frames[phase], sigma_mm)
{
}

SliceEdges::SliceEdges(const SliceGeometry& g, const std::vector<float>& image, double sigma_mm)
    : _geometry(g), _smoothed(smoothed(g, image, sigma_mm))
{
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
  // The change over each quarter-pixel step of the window, at its centre.
  std::vector<double> offsets, changes;
  for (double offset = around_mm - window_mm; offset <= around_mm + window_mm; offset += step)
  {
    const auto before = intensity(x + (offset - step / 2) * direction);
    const auto after = intensity(x + (offset + step / 2) * direction);
    if (before && after)
      offsets.push_back(offset), changes.push_back((rising ? 1 : -1) * (*after - *before));
  }
  if (offsets.empty())
    return around_mm;
  // The edge is the peak of the change that the crossing lies on, climbed
  // from the crossing: not the window's largest change, which beside a thin
  // wall is the tail of the wall's other, larger edge (the RV free wall's
  // drop from blood to wall, 220, against its drop from wall to background,
  // 50). Along a pixel row the bilinear image changes at one rate across a
  // pixel, so that the climb goes by runs of equal quarter-pixel steps.
  std::size_t k = std::ranges::min_element(offsets, {}, [&](double o) { return std::abs(o - around_mm); })
                  - offsets.begin();
  if (changes[k] <= 0)
    return around_mm;
  std::size_t first, last;
  for (;;)
  {
    const double level = changes[k] * (1 - 1e-6);
    first = k, last = k;
    while (first > 0 and changes[first - 1] >= level and changes[first - 1] <= changes[k] / (1 - 1e-6))
      --first;
    while (last + 1 < changes.size() and changes[last + 1] >= level
           and changes[last + 1] <= changes[k] / (1 - 1e-6))
      ++last;
    const double left = first > 0 ? changes[first - 1] : 0;
    const double right = last + 1 < changes.size() ? changes[last + 1] : 0;
    if (std::max(left, right) <= changes[k])
      break;
    k = left > right ? first - 1 : last + 1;
  }
  // The run's middle is the edge (its first would put every edge up to half
  // a pixel back along the search); a single steepest step is refined by
  // the parabola through it and its neighbours.
  if (last > first)
    return 0.5 * (offsets[first] + offsets[last]);
  if (k == 0 or k + 1 == changes.size())
    return offsets[k];
  const double below = changes[k - 1], above = changes[k + 1];
  const double curvature = below - 2 * changes[k] + above;
  return curvature < 0 ? offsets[k] + 0.5 * step * (below - above) / curvature : offsets[k];
}
} // namespace heart
