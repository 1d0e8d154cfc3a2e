#include "imaging/nifti_writer.h"
#include "imaging/itk_images.h"
#include "io/errors.h"

#include <itkImage.h>
#include <itkNiftiImageIO.h>

#include <cmath>
#include <fmt/format.h>

namespace heart
{
void write_nifti_stack(const std::vector<const CineSlice*>& slices, double spacing,
                       const std::filesystem::path& file)
{
  const CineSlice& first = *slices.front();
  const SliceGeometry& g = first.geometry;
  const int phases = first.phases();
  const double dt_ms = phases > 1 ? (first.trigger_ms.back() - first.trigger_ms.front()) / (phases - 1) : 1;
  // One time step for all: NIfTI has no time per phase.
  for (const CineSlice* slice : slices)
    for (int p = 0; p < phases; ++p)
      if (std::abs(slice->trigger_ms.at(p) - first.trigger_ms.front() - p * dt_ms) > 1e-3 * dt_ms)
        throw InputError(fmt::format("the phases of the slice '{}' are not {:.4g} ms apart: no "
                                     "NIfTI image of it",
                                     slice->description, dt_ms));
  using Image = itk::Image<float, 4>;
  auto image = Image::New();
  Image::RegionType region;
  region.SetSize({static_cast<itk::SizeValueType>(g.size[0]),
                  static_cast<itk::SizeValueType>(g.size[1]),
                  static_cast<itk::SizeValueType>(slices.size()),
                  static_cast<itk::SizeValueType>(phases)});
  image->SetRegions(region);
  image->Allocate();
  Image::SpacingType s;
  s[0] = g.spacing[0], s[1] = g.spacing[1], s[2] = spacing, s[3] = dt_ms / 1000;
  image->SetSpacing(s);
  itk_images::set_slice_geometry(*image, g); // the time axis from 0, by s[3]
  const std::size_t plane = static_cast<std::size_t>(g.size[0]) * g.size[1];
  float* out = image->GetBufferPointer();
  for (int p = 0; p < phases; ++p)
    for (std::size_t k = 0; k < slices.size(); ++k)
      std::copy(slices[k]->frames[p].begin(), slices[k]->frames[p].end(),
                out + (p * slices.size() + k) * plane);
  itk_images::write(*image, itk::NiftiImageIO::New(), file, "NIfTI file");
}

void write_nifti(const CineExamination& exam, const std::filesystem::path& folder,
                 const std::string& label)
{
  std::filesystem::create_directories(folder);
  const auto& sax = exam.short_axis;
  const SliceGeometry& g = sax.front().geometry;
  const double spacing = sax.size() > 1 ? dot(sax[1].geometry.origin - g.origin, g.normal) : g.thickness;
  std::vector<const CineSlice*> stack;
  for (std::size_t k = 0; k < sax.size(); ++k)
  {
    const SliceGeometry& s = sax[k].geometry;
    const Vec3 expected = g.origin + (k * spacing) * g.normal;
    if (s.size != g.size || norm(s.origin - expected) > 1e-3 || norm(s.row - g.row) > 1e-6
        || norm(s.column - g.column) > 1e-6)
      throw InputError(fmt::format("the short-axis slice '{}' is not on the stack's regular grid: "
                                   "no 4D NIfTI image of it",
                                   sax[k].description));
    stack.push_back(&sax[k]);
  }
  write_nifti_stack(stack, spacing, folder / fmt::format("{}_sax.nii.gz", label));
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
    write_nifti_stack({&exam.long_axis[k]}, exam.long_axis[k].geometry.thickness,
                folder / fmt::format("{}_lax_{:02d}.nii.gz", label, k + 1));
}
} // namespace heart
