#pragma once
// Conversions between the plain pixel arrays of cine slices and ITK images.
// Included by the imaging sources only: ITK stays inside the imaging target.
#include <itkImage.h>
#include <array>
#include <vector>

namespace heart::itk_images
{
using FloatImage = itk::Image<float, 2>;
using MaskImage = itk::Image<unsigned char, 2>;
using LabelImage = itk::Image<unsigned int, 2>;

/// An image of `size` (columns, rows) with unit spacing holding `pixels`.
template <typename Image, typename T>
typename Image::Pointer make(const std::array<int, 2>& size, const std::vector<T>& pixels)
{
  auto image = Image::New();
  typename Image::RegionType region;
  region.SetSize({static_cast<itk::SizeValueType>(size[0]), static_cast<itk::SizeValueType>(size[1])});
  image->SetRegions(region);
  image->Allocate();
  std::copy(pixels.begin(), pixels.end(), image->GetBufferPointer());
  return image;
}

template <typename T, typename Image>
std::vector<T> pixels(const Image& image)
{
  const auto n = image.GetLargestPossibleRegion().GetNumberOfPixels();
  return std::vector<T>(image.GetBufferPointer(), image.GetBufferPointer() + n);
}
} // namespace heart::itk_images
