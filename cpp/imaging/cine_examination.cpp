#include "imaging/cine_examination.h"
#include "imaging/itk_images.h"
#include "io/errors.h"

#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkMetaDataObject.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// One DICOM file: its geometry, phase and pixels.
struct DicomImage
{
  std::filesystem::path file;
  std::string description;
  SliceGeometry geometry;
  double trigger_ms;
  double cycle_ms;
  std::vector<float> pixels;
};

/// A tag's text without the padding DICOM gives odd-length values.
std::string tag(const itk::MetaDataDictionary& dictionary, const std::string& key)
{
  std::string value;
  itk::ExposeMetaData<std::string>(dictionary, key, value);
  const std::size_t last = value.find_last_not_of(std::string(" \0", 2));
  return last == std::string::npos ? "" : value.substr(0, last + 1);
}

/// The backslash-separated numbers of a DICOM tag; InputError unless there
/// are `count` of them.
std::vector<double> numbers(const itk::MetaDataDictionary& dictionary, const std::string& key,
                            const std::string& name, std::size_t count,
                            const std::filesystem::path& file)
{
  std::string text = tag(dictionary, key);
  std::replace(text.begin(), text.end(), '\\', ' ');
  std::istringstream in(text);
  std::vector<double> values;
  for (double v; in >> v;)
    values.push_back(v);
  in.clear();
  in >> std::ws; // what stopped the numbers: the end, or text that is not one
  if (!in.eof() || values.size() != count
      || !std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); }))
    throw InputError(fmt::format("DICOM file '{}': {} ({}) is missing or not {} numbers",
                                 file.string(), name, key, count));
  return values;
}

/// InputError unless the file holds the whole of its Pixel Data, of
/// `pixel_bytes` as its header gives them: GDCM reads a truncated file
/// without an error and fills in what is missing.
void check_pixel_data_complete(const std::filesystem::path& file, std::uint64_t pixel_bytes)
{
  // The element's header in the file: its tag, then the length (implicit VR)
  // or OB/OW, two reserved bytes and the length (explicit VR), little-endian;
  // the length even (an odd one padded). A compressed image's length is
  // undefined, matches none, and its decoder sees a cut stream.
  const std::uint64_t length = pixel_bytes + pixel_bytes % 2;
  std::ifstream in(file, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const std::string tag_bytes("\xe0\x7f\x10\x00", 4);
  const auto length_at = [&](std::size_t k)
  {
    std::uint32_t l = 0;
    for (int b = 3; b >= 0; --b)
      l = (l << 8) | static_cast<unsigned char>(bytes[k + b]);
    return l;
  };
  for (std::size_t k = bytes.find(tag_bytes); k != std::string::npos;
       k = bytes.find(tag_bytes, k + 1))
    for (std::size_t header : {8, 12})
      if (k + header <= bytes.size() and length_at(k + header - 4) == length)
      {
        if (k + header + length > bytes.size())
          throw InputError(fmt::format("DICOM file '{}' is truncated: its Pixel Data has {} of "
                                       "its {} bytes",
                                       file.string(), bytes.size() - k - header, length));
        return;
      }
}

/// The geometry tags' values make a slice: positive spacing and thickness,
/// row and column directions of unit length and at right angles.
void check_geometry(const std::vector<double>& orientation, const std::vector<double>& spacing,
                    double thickness, const std::filesystem::path& file)
{
  const Vec3 row = {orientation[0], orientation[1], orientation[2]},
             column = {orientation[3], orientation[4], orientation[5]};
  // Within what values written to a few digits can be.
  const auto unit = [](const Vec3& v) { return std::abs(norm(v) - 1) < 1e-2; };
  if (!unit(row) || !unit(column) || std::abs(dot(row, column)) > 1e-2)
    throw InputError(fmt::format("DICOM file '{}': ImageOrientationPatient (0020|0037) is not "
                                 "two directions of unit length at right angles",
                                 file.string()));
  if (spacing[0] <= 0 || spacing[1] <= 0)
    throw InputError(fmt::format("DICOM file '{}': PixelSpacing (0028|0030) is not positive",
                                 file.string()));
  if (thickness <= 0)
    throw InputError(fmt::format("DICOM file '{}': SliceThickness (0018|0050) is not positive",
                                 file.string()));
}

DicomImage read_image(const std::filesystem::path& file)
{
  using Image = itk::Image<float, 2>;
  auto io = itk::GDCMImageIO::New();
  const Image::Pointer loaded = itk_images::read<Image>(io, file, "DICOM file");
  const itk::MetaDataDictionary& d = io->GetMetaDataDictionary();
  std::uint64_t pixel_bits = 1;
  for (const auto [key, name] : {std::pair{"0028|0010", "Rows"}, {"0028|0011", "Columns"},
                                 {"0028|0100", "BitsAllocated"}, {"0028|0002", "SamplesPerPixel"}})
    pixel_bits *= static_cast<std::uint64_t>(numbers(d, key, name, 1, file)[0]);
  check_pixel_data_complete(file, pixel_bits / 8);
  DicomImage image;
  image.file = file;
  image.description = tag(d, "0008|103e");
  const auto position = numbers(d, "0020|0032", "ImagePositionPatient", 3, file);
  const auto orientation = numbers(d, "0020|0037", "ImageOrientationPatient", 6, file);
  const auto spacing = numbers(d, "0028|0030", "PixelSpacing", 2, file);
  const double thickness = numbers(d, "0018|0050", "SliceThickness", 1, file)[0];
  check_geometry(orientation, spacing, thickness, file);
  SliceGeometry& g = image.geometry;
  g.origin = {position[0], position[1], position[2]};
  g.row = normalised({orientation[0], orientation[1], orientation[2]});
  g.column = normalised({orientation[3], orientation[4], orientation[5]});
  g.normal = normalised(cross(g.row, g.column));
  // PixelSpacing is (between rows, between columns).
  g.spacing = {spacing[1], spacing[0]};
  const Image::SizeType size = loaded->GetLargestPossibleRegion().GetSize();
  g.size = {static_cast<int>(size[0]), static_cast<int>(size[1])};
  g.thickness = thickness;
  image.trigger_ms = numbers(d, "0018|1060", "TriggerTime", 1, file)[0];
  // NominalInterval is optional (type 3; some scanners write 0): without
  // it the cycle is the phases'.
  const double interval = tag(d, "0018|1062").empty()
                              ? NAN
                              : numbers(d, "0018|1062", "NominalInterval", 1, file)[0];
  image.cycle_ms = interval > 0 ? interval : NAN;
  const float* begin = loaded->GetBufferPointer();
  image.pixels.assign(begin, begin + size[0] * size[1]);
  return image;
}

/// The slice a file belongs to: its plane (position and orientation), to
/// 0.01 mm and 1e-4.
std::string slice_key(const SliceGeometry& g)
{
  return fmt::format("{:.2f} {:.2f} {:.2f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f}",
                     g.origin[0], g.origin[1], g.origin[2], g.row[0], g.row[1], g.row[2],
                     g.column[0], g.column[1], g.column[2]);
}

/// The slice of `images`, named by their folder, or by its first file where
/// the folder holds other slices too.
CineSlice make_slice(std::vector<DicomImage>& images, bool folder_shared)
{
  std::sort(images.begin(), images.end(),
            [](const DicomImage& a, const DicomImage& b) { return a.trigger_ms < b.trigger_ms; });
  CineSlice slice;
  slice.source = folder_shared ? images.front().file.string()
                               : images.front().file.parent_path().string();
  slice.description = images.front().description;
  slice.geometry = images.front().geometry;
  slice.cycle_ms = images.front().cycle_ms;
  if (images.size() < 2)
    throw InputError(fmt::format("DICOM slice in '{}' has one phase only: not a cine series",
                                 slice.source));
  for (std::size_t p = 0; p < images.size(); ++p)
  {
    if (p > 0 && images[p].trigger_ms == images[p - 1].trigger_ms)
      throw InputError(fmt::format("DICOM files '{}' and '{}' are the same slice at the same "
                                   "TriggerTime {} ms",
                                   images[p - 1].file.string(), images[p].file.string(),
                                   images[p].trigger_ms));
    if (images[p].geometry.size != slice.geometry.size)
      throw InputError(fmt::format("DICOM file '{}' has another image size than its slice",
                                   images[p].file.string()));
    slice.trigger_ms.push_back(images[p].trigger_ms);
    slice.frames.push_back(std::move(images[p].pixels));
  }
  return slice;
}
} // namespace

CineExamination arrange_examination(std::vector<CineSlice> slices, const std::string& source)
{
  for (const CineSlice& s : slices)
    if (s.phases() != slices.front().phases())
      throw InputError(fmt::format("the slice in '{}' has {} phases, the slice in '{}' {}",
                                   s.source, s.phases(), slices.front().source,
                                   slices.front().phases()));

  // The short-axis stack: the largest set of parallel slices (normals within
  // 5 degrees).
  const double parallel = std::cos(5 * M_PI / 180);
  std::size_t best = 0, best_count = 0;
  for (std::size_t a = 0; a < slices.size(); ++a)
  {
    std::size_t count = 0;
    for (const CineSlice& s : slices)
      count += std::abs(dot(s.geometry.normal, slices[a].geometry.normal)) > parallel;
    if (count > best_count)
      best = a, best_count = count;
  }
  CineExamination exam;
  exam.short_axis_normal = slices[best].geometry.normal;
  // A long-axis plane contains the short-axis normal: within 30 degrees.
  const double across = std::sin(30 * M_PI / 180);
  for (CineSlice& s : slices)
  {
    const double c = std::abs(dot(s.geometry.normal, exam.short_axis_normal));
    if (c > parallel)
      exam.short_axis.push_back(std::move(s));
    else if (c < across)
      exam.long_axis.push_back(std::move(s));
    else
      throw InputError(fmt::format(
          "the slice in '{}' ({}) is at {:.0f} degrees to the short-axis stack: neither a "
          "short- nor a long-axis slice",
          s.source, s.description, std::acos(c) * 180 / M_PI));
  }
  if (exam.short_axis.size() < 2)
    throw InputError(fmt::format("'{}' has no short-axis stack (fewer than two "
                                 "parallel slices)",
                                 source));
  const Vec3 n = exam.short_axis_normal;
  std::sort(exam.short_axis.begin(), exam.short_axis.end(),
            [&n](const CineSlice& a, const CineSlice& b)
            { return dot(a.geometry.origin, n) < dot(b.geometry.origin, n); });
  return exam;
}

CineExamination read_cine_dicom(const std::filesystem::path& folder)
{
  if (!std::filesystem::is_directory(folder))
    throw InputError(fmt::format("DICOM folder '{}' does not exist", folder.string()));
  gdcm::Trace::WarningOff(); // anonymised files carry private tags GDCM warns about

  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  auto probe = itk::GDCMImageIO::New();
  std::map<std::string, std::vector<DicomImage>> by_slice;
  std::vector<std::filesystem::path> unreadable;
  for (const auto& file : files)
  {
    // A file named .dcm that GDCM does not recognise is corrupt; other files
    // (notes, DICOMDIR indexes, or images without the extension that are
    // corrupt) are left out, and named where the images they leave fall short.
    const bool named_dicom = file.extension() == ".dcm" || file.extension() == ".DCM";
    if (!probe->CanReadFile(file.c_str()))
    {
      if (named_dicom)
        throw InputError(fmt::format("'{}' is not a readable DICOM file", file.string()));
      unreadable.push_back(file);
      continue;
    }
    DicomImage image = read_image(file);
    by_slice[slice_key(image.geometry)].push_back(std::move(image));
  }
  if (by_slice.empty())
    throw InputError(fmt::format("no DICOM image under '{}'", folder.string()));

  // A folder of several slices names none of them.
  std::map<std::filesystem::path, std::set<std::string>> slices_in_folder;
  for (const auto& [key, images] : by_slice)
    for (const DicomImage& image : images)
      slices_in_folder[image.file.parent_path()].insert(key);
  if (!unreadable.empty())
    spdlog::warn("left out {} files under {} that are not readable DICOM, e.g. '{}'",
                 unreadable.size(), folder.string(), unreadable.front().string());
  const auto arranged = [&]
  {
    try
    {
      std::vector<CineSlice> slices;
      for (auto& [key, images] : by_slice)
        slices.push_back(
            make_slice(images, slices_in_folder[images.front().file.parent_path()].size() > 1));
      return arrange_examination(std::move(slices), folder.string());
    }
    catch (const InputError& e)
    {
      if (unreadable.empty())
        throw;
      throw InputError(fmt::format("{} ({} files under '{}' are not readable DICOM and were "
                                   "left out, e.g. '{}')",
                                   e.what(), unreadable.size(), folder.string(),
                                   unreadable.front().string()));
    }
  };
  CineExamination exam = arranged();
  spdlog::info("read {} files under {}: {} short-axis and {} long-axis slices, {} phases",
               files.size(), folder.string(), exam.short_axis.size(), exam.long_axis.size(),
               exam.phases());
  return exam;
}
} // namespace heart
