#pragma once
// Conversions between the plain pixel arrays of cine slices and ITK images.
// Included by the imaging sources only: ITK stays inside the imaging target.
#include "imaging/slice_geometry.h"
#include "io/errors.h"
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <array>
#include <filesystem>
#include <fmt/format.h>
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
/// A slice's position and orientation on a 3D or 4D image: the origin and
/// the spatial directions (row, column, normal); any time axis is left as
/// it is.
template <typename Image>
void set_slice_geometry(Image& image, const SliceGeometry& g)
{
  typename Image::PointType origin = image.GetOrigin();
  typename Image::DirectionType direction = image.GetDirection();
  for (int r = 0; r < 3; ++r)
  {
    origin[r] = g.origin[r];
    direction(r, 0) = g.row[r];
    direction(r, 1) = g.column[r];
    direction(r, 2) = g.normal[r];
  }
  image.SetOrigin(origin);
  image.SetDirection(direction);
}

/// An empty 3D image of one slice, one voxel (its thickness) deep, with the
/// slice's pixel spacing, position and orientation.
template <typename Image>
typename Image::Pointer slice_volume(const SliceGeometry& g)
{
  auto image = Image::New();
  typename Image::RegionType region;
  region.SetSize({static_cast<itk::SizeValueType>(g.size[0]),
                  static_cast<itk::SizeValueType>(g.size[1]), 1});
  image->SetRegions(region);
  image->Allocate();
  typename Image::SpacingType spacing;
  spacing[0] = g.spacing[0], spacing[1] = g.spacing[1], spacing[2] = g.thickness;
  image->SetSpacing(spacing);
  set_slice_geometry(*image, g);
  return image;
}

/// `file` read by `io`; ITK's failure is an InputError naming the file as
/// `kind` ("DICOM file").
template <typename Image>
typename Image::Pointer read(itk::ImageIOBase* io, const std::filesystem::path& file,
                             const std::string& kind)
{
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetImageIO(io);
  reader->SetFileName(file.string());
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw InputError(
        fmt::format("cannot read {} '{}': {}", kind, file.string(), e.GetDescription()));
  }
  return reader->GetOutput();
}

/// `image` written to `file` by `io`; ITK's failure is an InputError
/// naming the file as `kind`.
template <typename Image>
void write(const Image& image, itk::ImageIOBase* io, const std::filesystem::path& file,
           const std::string& kind)
{
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetImageIO(io);
  writer->SetInput(&image);
  writer->SetFileName(file.string());
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw InputError(
        fmt::format("cannot write {} '{}': {}", kind, file.string(), e.GetDescription()));
  }
}
} // namespace heart::itk_images
