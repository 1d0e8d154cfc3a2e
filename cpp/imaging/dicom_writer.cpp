#include "imaging/dicom_writer.h"
#include "imaging/itk_images.h"
#include "io/errors.h"

#include <gdcmUIDGenerator.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkMetaDataObject.h>

#include <cmath>
#include <fmt/format.h>

namespace heart
{
namespace
{
using Image = itk::Image<unsigned short, 3>;

/// A DICOM decimal string: as many digits as its 16 characters hold.
std::string decimal(double v)
{
  for (int digits = 15;; --digits)
    if (std::string s = fmt::format("{:.{}g}", v, digits); s.size() <= 16 || digits == 6)
      return s;
}

std::string vector_text(const Vec3& v)
{
  return fmt::format("{}\\{}\\{}", decimal(v[0]), decimal(v[1]), decimal(v[2]));
}

/// One phase of a slice as a one-slice 3D image: ITK takes the patient
/// position and orientation from its origin and direction.
Image::Pointer slice_image(const CineSlice& slice, int phase)
{
  auto image = itk_images::slice_volume<Image>(slice.geometry);
  unsigned short* out = image->GetBufferPointer();
  const std::vector<float>& in = slice.frames[phase];
  for (std::size_t p = 0; p < in.size(); ++p)
  {
    if (!(in[p] <= 65535))
      throw ComputationError(fmt::format("{}: an intensity of {} does not fit 16 bits",
                                         slice.description, in[p]));
    out[p] = static_cast<unsigned short>(std::lround(std::max(0.0f, in[p])));
  }
  return image;
}

void write_series(const CineSlice& slice, const std::filesystem::path& folder, int series,
                  const std::string& study, const std::string& frame_of_reference)
{
  std::filesystem::create_directories(folder);
  gdcm::UIDGenerator uids;
  const std::string series_uid = uids.Generate();
  for (int phase = 0; phase < slice.phases(); ++phase)
  {
    Image::Pointer image = slice_image(slice, phase);
    itk::MetaDataDictionary& d = image->GetMetaDataDictionary();
    const auto set = [&d](const std::string& key, const std::string& value)
    { itk::EncapsulateMetaData<std::string>(d, key, value); };
    set("0008|0016", "1.2.840.10008.5.1.4.1.1.4"); // MR Image Storage
    set("0008|0018", uids.Generate());
    set("0008|0060", "MR");
    set("0008|103e", slice.description);
    set("0010|0010", "Synthetic^Heart");
    set("0010|0020", "SYNTHETIC");
    set("0018|0050", decimal(slice.geometry.thickness));
    set("0018|1060", decimal(slice.trigger_ms[phase]));
    set("0018|1090", std::to_string(slice.phases()));
    set("0020|000d", study);
    set("0020|000e", series_uid);
    set("0020|0011", std::to_string(series));
    set("0020|0013", std::to_string(phase + 1));
    set("0020|0032", vector_text(slice.geometry.origin));
    set("0020|0037", fmt::format("{}\\{}", vector_text(slice.geometry.row),
                                 vector_text(slice.geometry.column)));
    set("0020|0052", frame_of_reference);
    set("0028|0030", fmt::format("{}\\{}", decimal(slice.geometry.spacing[1]),
                                 decimal(slice.geometry.spacing[0])));
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    itk_images::write(*image, io, folder / fmt::format("phase_{:03d}.dcm", phase + 1),
                      "DICOM file");
  }
}
} // namespace

void write_dicom(const CineExamination& exam, const std::filesystem::path& folder,
                 const std::string& label)
{
  gdcm::UIDGenerator uids;
  const std::string study = uids.Generate(), frame_of_reference = uids.Generate();
  int series = 1;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    write_series(exam.short_axis[k], folder / fmt::format("{}_sax_{:02d}", label, k + 1),
                 series++, study, frame_of_reference);
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
    write_series(exam.long_axis[k], folder / fmt::format("{}_lax_{:02d}", label, k + 1),
                 series++, study, frame_of_reference);
}
} // namespace heart
