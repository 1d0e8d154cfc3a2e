#include "app/commands.h"
#include "geometry/disc_volumes.h"
#include "geometry/ejection_fraction.h"
#include "imaging/dicom_writer.h"
#include "imaging/nifti_writer.h"
#include "io/mesh_motion_file.h"
#include "io/on_rank_zero.h"
#include "io/result_directory.h"
#include "io/units.h"
#include "synthesis/synthetic_mri.h"

#include <chrono>
#include <fstream>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// The known transform the images are made in: rotations about x, y, z
/// (in that order), a scale, then the offset.
AffineMap image_transform(const Config& config)
{
  const std::vector<double>& angles = config.numbers("image.rotation_deg");
  const std::vector<double>& offset = config.numbers("image.offset_mm");
  const double scale = config.real("image.scale");
  using Matrix = std::array<std::array<double, 3>, 3>;
  const auto multiply = [](const Matrix& a, const Matrix& b)
  {
    Matrix c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          c[i][j] += a[i][k] * b[k][j];
    return c;
  };
  Matrix m = {{{scale, 0, 0}, {0, scale, 0}, {0, 0, scale}}};
  for (int axis = 0; axis < 3 && !angles.empty(); ++axis)
  {
    const double c = std::cos(angles[axis] * M_PI / 180), s = std::sin(angles[axis] * M_PI / 180);
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    Matrix r{};
    r[axis][axis] = 1, r[a][a] = c, r[a][b] = -s, r[b][a] = s, r[b][b] = c;
    m = multiply(r, m);
  }
  return {m, offset.empty() ? Vec3{0, 0, 0} : Vec3{offset[0], offset[1], offset[2]}};
}

/// The true surfaces' sections by every slice plane, as an analyst's
/// contour points (the GPFile format `heart fit --reference` reads): the
/// midpoints of the section segments, where the images show them. A slice
/// whose heart lies `shift` from where its geometry puts it shows the section
/// at its points + shift.
std::string contour_points(const HeartShape& heart, const CineExamination& exam,
                           const SlicePlan& plan, int frame)
{
  constexpr std::array<const char*, 4> kinds
      = {"LV_ENDOCARDIAL", "LV_EPICARDIAL", "RV_FREEWALL", "RV_EPICARDIAL"};
  std::string text = "x\ty\tz\tcontour type\tframeID\tweight\ttime frame\n";
  int id = 0;
  const auto add = [&](const CineSlice& slice, const Vec3& shift, const char* axis)
  {
    ++id;
    const SliceGeometry& g = slice.geometry;
    for (HeartSurface s : heart_surfaces)
      for (const auto& [p, q] : plane_section(heart.surfaces[static_cast<int>(s)], g.origin, g.normal))
      {
        const Vec3 m = 0.5 * (p + q) + shift;
        text += fmt::format("{:.5f}\t{:.5f}\t{:.5f}\t{}_{}\t{}\t1.0\t{}\n", m[0], m[1], m[2], axis,
                            kinds[static_cast<int>(s)], id, frame);
      }
  };
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    add(exam.short_axis[k], plan.short_axis_shift[k], "SAX");
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
    add(exam.long_axis[k], plan.long_axis_shift[k], "LAX");
  return text;
}

/// Each slice's in-plane shift (where the heart lies from where the
/// slice's geometry puts it).
nlohmann::json shifts_json(const CineExamination& exam, const SlicePlan& plan)
{
  nlohmann::json shifts = nlohmann::json::array();
  const auto add = [&](const std::vector<CineSlice>& slices, const std::vector<Vec3>& shift)
  {
    for (std::size_t k = 0; k < slices.size(); ++k)
    {
      const Vec3& n = slices[k].geometry.normal;
      shifts.push_back({{"slice", slices[k].description},
                        {"shift", {shift[k][0], shift[k][1], shift[k][2]}},
                        {"normal", {n[0], n[1], n[2]}}});
    }
  };
  add(exam.short_axis, plan.short_axis_shift);
  add(exam.long_axis, plan.long_axis_shift);
  return shifts;
}

nlohmann::json cavity_json(const std::vector<double>& ml)
{
  const EjectionFraction ef = EjectionFraction::of(ml);
  return {{"edv_ml", ef.edv},
          {"esv_ml", ef.esv},
          {"ef_percent", ef.percent()},
          {"ed_frame", ef.ed_index},
          {"es_frame", ef.es_index}};
}
} // namespace

void run_image(const Config& config, const std::filesystem::path& motion_file,
               const std::filesystem::path& out, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const AffineMap map = image_transform(config);
  const MeshMotion motion = carried(read_mesh_motion(motion_file), map);
  ResultDirectory results(comm, out);
  const SyntheticMriOptions options = SyntheticMriOptions::from_config(config);
  const SlicePlan plan = plan_slices(heart_frame(motion), options);

  std::vector<HeartShape> shapes;
  std::vector<double> lv, rv, myocardium;
  for (int f = 0; f < motion.frames(); ++f)
  {
    shapes.push_back(heart_shape(motion, f, 0));
    lv.push_back(shapes.back().cavity_volume(0) * units::mm3 / units::ml);
    rv.push_back(shapes.back().cavity_volume(1) * units::mm3 / units::ml);
    myocardium.push_back(shapes.back().myocardium_volume() * units::mm3 / units::ml);
  }
  spdlog::info("imaging {} frames on {} short-axis and {} long-axis slices ({} x {} pixels of "
               "{} mm)",
               motion.frames(), plan.short_axis.size(), plan.long_axis.size(),
               plan.short_axis.front().size[0], plan.short_axis.front().size[1],
               options.pixel_mm);
  const SyntheticMri mri = image_beat(shapes, motion.t_ms, plan, options, comm);
  // The cavities as cardiac MRI reports them, on the short-axis slices.
  std::vector<Plane> planes;
  for (const SliceGeometry& g : plan.short_axis)
    planes.push_back({g.origin, g.normal});
  std::vector<double> lv_discs, rv_discs;
  const auto discs = [&](const HeartShape& shape, HeartSurface endocardium)
  { return disc_volume(shape.surfaces[static_cast<int>(endocardium)], planes) * units::mm3 / units::ml; };
  for (const HeartShape& shape : shapes)
  {
    lv_discs.push_back(discs(shape, HeartSurface::lv_endocardium));
    rv_discs.push_back(discs(shape, HeartSurface::rv_endocardium));
  }

  const nlohmann::json lv_json = cavity_json(lv), rv_json = cavity_json(rv);
  const int es = lv_json["es_frame"].get<int>();
  const std::filesystem::path cine = results.file("cine"), tagged = results.file("tagged"),
                              nifti = results.file("nifti"), reference = results.file("reference");
  on_rank_zero(comm,
               [&]
               {
                 write_dicom(mri.cine, cine, "cine");
                 write_dicom(mri.tagged, tagged, "tagged");
                 write_nifti(mri.cine, nifti, "cine");
                 write_nifti(mri.tagged, nifti, "tagged");
                 std::filesystem::create_directories(reference);
                 for (int f : {0, es})
                 {
                   const auto file = reference / fmt::format("GPFile_{:03d}.txt", f);
                   std::ofstream points(file);
                   points << contour_points(shapes[f], mri.cine, plan, f);
                   points.close();
                   if (!points)
                     throw std::runtime_error("cannot write " + file.string());
                 }
               });
  const SliceGeometry& g = plan.short_axis.front();
  nlohmann::json truth = {
      {"motion", motion_file.string()},
      {"transform",
       {{"matrix", map.matrix},
        {"offset_mm", {map.offset[0], map.offset[1], map.offset[2]}},
        {"rotation_deg", config.numbers("image.rotation_deg")},
        {"scale", config.real("image.scale")}}},
      {"images",
       {{"short_axis", plan.short_axis.size()},
        {"long_axis", plan.long_axis.size()},
        {"phases", motion.frames()},
        {"pixel_mm", options.pixel_mm},
        {"pixels", g.size[0]},
        {"slice_thickness_mm", options.thickness_mm},
        {"slice_spacing_mm", options.spacing_mm},
        {"noise", options.noise},
        {"tag_spacing_mm", options.tag_spacing_mm}}},
      {"volumes_ml",
       {{"t_ms", motion.t_ms}, {"lv_cavity", lv}, {"rv_cavity", rv}, {"myocardium", myocardium}}},
      {"disc_volumes_ml", {{"lv_cavity", lv_discs}, {"rv_cavity", rv_discs}}},
      {"ef_percent_discs",
       {{"lv", EjectionFraction::of(lv_discs).percent()},
        {"rv", EjectionFraction::of(rv_discs).percent()}}},
      {"lv", lv_json},
      {"rv", rv_json},
      {"reference_frames", {0, es}},
      {"slice_shifts_mm", shifts_json(mri.cine, plan)},
  };
  spdlog::info("truth: LV EDV {:.1f} ml, ESV {:.1f} ml, EF {:.1f} %; RV EF {:.1f} %",
               lv_json["edv_ml"].get<double>(), lv_json["esv_ml"].get<double>(),
               lv_json["ef_percent"].get<double>(), rv_json["ef_percent"].get<double>());
  results.commit(truth, start, "truth.json");
}
} // namespace heart
