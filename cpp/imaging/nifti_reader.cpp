#include "imaging/nifti_reader.h"
#include "imaging/itk_images.h"
#include "io/errors.h"

#include <itkImage.h>
#include <itkMetaDataObject.h>
#include <itkNiftiImageIO.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
using Image = itk::Image<float, 4>;

/// The slices of one file.
std::vector<CineSlice> read_slices(const std::filesystem::path& file)
{
  if (!std::filesystem::is_regular_file(file))
    throw InputError(fmt::format("NIfTI file '{}' does not exist", file.string()));
  auto io = itk::NiftiImageIO::New();
  if (!io->CanReadFile(file.c_str()))
    throw InputError(fmt::format("'{}' is not a readable NIfTI file", file.string()));
  io->SetFileName(file.string());
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw InputError(fmt::format("cannot read NIfTI file '{}': {}", file.string(), e.GetDescription()));
  }
  // Without a qform or sform a NIfTI file does not say where its voxels are:
  // its axes would be taken for the patient's.
  const auto xform = [&](const char* key)
  {
    std::string name;
    itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), key, name);
    return name;
  };
  if (xform("qform_code_name") == "NIFTI_XFORM_UNKNOWN" and xform("sform_code_name") == "NIFTI_XFORM_UNKNOWN")
    throw InputError(fmt::format("NIfTI file '{}' has no orientation (qform_code and sform_code "
                                 "are 0): where its slices lie in the patient is unknown",
                                 file.string()));
  const unsigned dimensions = io->GetNumberOfDimensions();
  if (dimensions != 4)
    throw InputError(fmt::format("NIfTI file '{}' has {} dimensions: a cine is 4D (columns, "
                                 "rows, slices, phases)",
                                 file.string(), dimensions));
  const Image::Pointer loaded = itk_images::read<Image>(io, file, "NIfTI file");
  const Image& image = *loaded;
  const auto size = image.GetLargestPossibleRegion().GetSize();
  const auto spacing = image.GetSpacing();
  const auto origin = image.GetOrigin();
  const auto direction = image.GetDirection();
  const int slices = static_cast<int>(size[2]), phases = static_cast<int>(size[3]);
  if (phases < 2)
    throw InputError(fmt::format("NIfTI file '{}' has one phase only: not a cine", file.string()));
  // A cine's phases are some tens of ms apart; a time step of none (0, or
  // 1 s where a writer left the units unknown) is no cine's.
  if (!(spacing[3] > 0 and spacing[3] < 0.5))
    throw InputError(fmt::format("NIfTI file '{}': its phases are {} s apart (pixdim[4], read as 1 "
                                 "where it is 0); a cine's are some tens of ms",
                                 file.string(), spacing[3]));

  std::vector<CineSlice> out;
  const Vec3 row = {direction(0, 0), direction(1, 0), direction(2, 0)};
  const Vec3 column = {direction(0, 1), direction(1, 1), direction(2, 1)};
  const Vec3 across = {direction(0, 2), direction(1, 2), direction(2, 2)};
  const std::size_t plane = size[0] * size[1];
  const float* pixels = image.GetBufferPointer();
  for (int k = 0; k < slices; ++k)
  {
    CineSlice slice;
    slice.source = slices > 1 ? fmt::format("{} slice {}", file.string(), k + 1) : file.string();
    slice.description = slice.source;
    SliceGeometry& g = slice.geometry;
    g.row = normalised(row), g.column = normalised(column), g.normal = normalised(cross(row, column));
    g.spacing = {spacing[0], spacing[1]};
    g.size = {static_cast<int>(size[0]), static_cast<int>(size[1])};
    g.thickness = spacing[2];
    g.origin = Vec3{origin[0], origin[1], origin[2]} + (k * spacing[2]) * across;
    for (int p = 0; p < phases; ++p)
    {
      const float* first = pixels + (static_cast<std::size_t>(p) * slices + k) * plane;
      slice.frames.emplace_back(first, first + plane);
      slice.trigger_ms.push_back(1000 * p * spacing[3]);
    }
    out.push_back(std::move(slice));
  }
  return out;
}
} // namespace

CineExamination read_cine_nifti(const std::vector<std::filesystem::path>& files)
{
  std::vector<CineSlice> slices;
  for (const auto& file : files)
    for (CineSlice& s : read_slices(file))
      slices.push_back(std::move(s));
  if (slices.empty())
    throw InputError("no NIfTI file given");
  CineExamination exam = arrange_examination(std::move(slices), files.front().parent_path().string());
  spdlog::info("read {} NIfTI files: {} short-axis and {} long-axis slices, {} phases", files.size(),
               exam.short_axis.size(), exam.long_axis.size(), exam.phases());
  return exam;
}
} // namespace heart
