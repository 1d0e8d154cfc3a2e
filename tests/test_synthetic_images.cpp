// The synthetic images: the rasteriser against closed-form sections of a
// cube, and the DICOM writer against the reader (geometry, times and pixels
// back as written; the series the reader must refuse).
#include "imaging/cine_examination.h"
#include "imaging/dicom_writer.h"
#include "imaging/nifti_reader.h"
#include "imaging/nifti_writer.h"
#include "io/errors.h"
#include "synthesis/slice_rasteriser.h"
#include "temporary_folder.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>

using namespace heart;

namespace
{
/// The cube [0, 10]^3 mm as six tetrahedra about its diagonal (0,0,0)-(10,10,10),
/// moved by `shift`; its material where it was before.
HeartShape cube(const Vec3& shift)
{
  const auto corner = [](int k) { return Vec3{10.0 * (k & 1), 10.0 * ((k >> 1) & 1), 10.0 * ((k >> 2) & 1)}; };
  constexpr std::array<std::array<int, 4>, 6> tets
      = {{{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};
  HeartShape shape;
  for (const auto& t : tets)
  {
    Tetrahedron material, moved;
    for (int v = 0; v < 4; ++v)
      material[v] = corner(t[v]), moved[v] = corner(t[v]) + shift;
    shape.cells.push_back(moved);
    shape.material.push_back(material);
  }
  return shape;
}

/// The cube's surface as 12 triangles.
std::vector<Triangle> cube_surface(const Vec3& shift)
{
  std::vector<Triangle> surface;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {0.0, 10.0})
    {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      std::array<Vec3, 4> q;
      for (int k = 0; k < 4; ++k)
      {
        q[k][axis] = side;
        q[k][a] = 10.0 * (k == 1 || k == 2);
        q[k][b] = 10.0 * (k >= 2);
        q[k] = q[k] + shift;
      }
      surface.push_back({q[0], q[1], q[2]});
      surface.push_back({q[0], q[2], q[3]});
    }
  return surface;
}

/// A slice normal to z through z = 5, pixels of 0.5 mm whose edges fall on
/// the cube's faces.
SliceGeometry axial_slice()
{
  SliceGeometry g;
  g.row = {1, 0, 0}, g.column = {0, 1, 0}, g.normal = {0, 0, 1};
  g.spacing = {0.5, 0.5};
  g.size = {40, 40};
  g.thickness = 2;
  g.origin = {-4.75, -4.75, 5};
  return g;
}

double sum(const std::vector<float>& v)
{
  double s = 0;
  for (float x : v)
    s += x;
  return s;
}
} // namespace

TEST(SliceRasteriser, MyocardiumOfACubeIsItsSection)
{
  const SliceGeometry g = axial_slice();
  const SliceContents c = rasterise(cube({0, 0, 0}), g, 3, [](const Vec3&) { return 0.0; });
  // The section is 10 x 10 mm whatever the depth within the slab.
  EXPECT_NEAR(sum(c.myocardium) * g.pixel_area(), 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(*std::max_element(c.myocardium.begin(), c.myocardium.end()), 1.0);
}

TEST(SliceRasteriser, MaterialFieldFollowsTheMotion)
{
  // Moved by d, the material at x was at x - d: the field X_0 averaged over
  // a pixel's samples is the pixel centre's x_0 - d_0.
  const Vec3 d = {1.0, -1.5, 0.2};
  const SliceGeometry g = axial_slice();
  const SliceContents c = rasterise(cube(d), g, 3, [](const Vec3& X) { return X[0]; });
  int inside = 0;
  for (int j = 0; j < g.size[1]; ++j)
    for (int i = 0; i < g.size[0]; ++i)
    {
      const std::size_t p = i + j * g.size[0];
      if (c.myocardium[p] < 1)
        continue;
      ++inside;
      EXPECT_NEAR(c.myocardium_field[p], g.point(i, j)[0] - d[0], 1e-5);
    }
  EXPECT_EQ(inside, 20 * 20);
}

TEST(SliceRasteriser, BloodOfAClosedSurfaceIsItsSection)
{
  const SliceGeometry g = axial_slice();
  HeartShape shape;
  shape.cavities[0] = cube_surface({0.25, 0.1, 0});
  const SliceContents c = rasterise(shape, g, 3, [](const Vec3&) { return 0.0; });
  // Shifted off the pixel edges: the samples see the square to 1/6 pixel.
  EXPECT_NEAR(sum(c.blood) * g.pixel_area(), 100.0, 2 * 10 * g.spacing[0] / 6);
  EXPECT_EQ(sum(c.myocardium), 0);
  shape.cavities[0] = cube_surface({0, 0, 0});
  EXPECT_NEAR(sum(rasterise(shape, g, 3, [](const Vec3&) { return 0.0; }).blood) * g.pixel_area(),
              100.0, 1e-9);
}

namespace
{
/// The running test's temporary folder, removed at its end.
TemporaryFolder test_folder()
{
  const auto* unit = ::testing::UnitTest::GetInstance();
  return TemporaryFolder("heart_dicom_" + std::to_string(unit->random_seed()) + "_"
                         + unit->current_test_info()->name());
}

/// A slice through `centre` with the given in-plane directions, `phases`
/// frames of integer intensities.
CineSlice slice(const Vec3& centre, const Vec3& row, const Vec3& column, int phases, unsigned seed)
{
  CineSlice s;
  s.description = "an odd slice";
  SliceGeometry& g = s.geometry;
  g.row = normalised(row), g.column = normalised(column), g.normal = cross(g.row, g.column);
  g.spacing = {1.40625, 1.25};
  g.size = {24, 20};
  g.thickness = 6;
  g.origin = centre - 12 * g.spacing[0] * g.row - 10 * g.spacing[1] * g.column;
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> value(0, 4000);
  for (int p = 0; p < phases; ++p)
  {
    s.trigger_ms.push_back(12.5 + 37.25 * p);
    std::vector<float> frame(24 * 20);
    for (float& v : frame)
      v = static_cast<float>(value(random));
    s.frames.push_back(frame);
  }
  return s;
}

/// Two oblique short-axis slices 17.7 mm apart and one long-axis slice.
CineExamination oblique_examination(int phases)
{
  const Vec3 row = normalised({0.7, -0.5, 0.2}), across = normalised(cross(row, {0.1, 0.3, 1}));
  const Vec3 normal = cross(row, across);
  CineExamination exam;
  exam.short_axis.push_back(slice({-193.726, -90.5545, -81.5185}, row, across, phases, 1));
  exam.short_axis.push_back(
      slice(Vec3{-193.726, -90.5545, -81.5185} + 17.7 * normal, row, across, phases, 2));
  exam.long_axis.push_back(slice({-180.0, -85.0, -70.0}, normal, across, phases, 3));
  exam.short_axis_normal = normal;
  return exam;
}

/// Origins and spacings alike to `position_mm`, row and column directions to
/// `direction`, and the same size.
void expect_same_geometry(const SliceGeometry& g, const SliceGeometry& h, double position_mm,
                          double direction)
{
  EXPECT_LT(norm(g.origin - h.origin), position_mm);
  EXPECT_LT(norm(g.row - h.row), direction);
  EXPECT_LT(norm(g.column - h.column), direction);
  EXPECT_EQ(g.size, h.size);
  EXPECT_NEAR(g.spacing[0], h.spacing[0], position_mm);
  EXPECT_NEAR(g.spacing[1], h.spacing[1], position_mm);
}

/// same(read, written) for every slice of oblique_examination: the two
/// short-axis ones matched by position (a reader orders the stack along its
/// normal) and the long-axis one.
template <class Same>
void compare_slices(const CineExamination& read, const CineExamination& written, Same same)
{
  int matched = 0;
  for (const CineSlice& w : written.short_axis)
    for (const CineSlice& r : read.short_axis)
      if (norm(r.geometry.origin - w.geometry.origin) < 1)
        same(r, w), ++matched;
  EXPECT_EQ(matched, 2);
  same(read.long_axis[0], written.long_axis[0]);
}
} // namespace

TEST(DicomWriter, TheReaderGetsBackTheGeometryTimesAndPixels)
{
  const TemporaryFolder folder = test_folder();
  const CineExamination written = oblique_examination(3);
  write_dicom(written, folder.path, "cine");
  const CineExamination read = read_cine_dicom(folder.path);
  ASSERT_EQ(read.short_axis.size(), 2u);
  ASSERT_EQ(read.long_axis.size(), 1u);
  EXPECT_NEAR(std::abs(dot(read.short_axis_normal, written.short_axis_normal)), 1, 1e-12);
  compare_slices(read, written,
                 [](const CineSlice& a, const CineSlice& b)
                 {
                   expect_same_geometry(a.geometry, b.geometry, 1e-9, 1e-12);
                   EXPECT_DOUBLE_EQ(a.geometry.thickness, b.geometry.thickness);
                   EXPECT_EQ(a.trigger_ms, b.trigger_ms);
                   EXPECT_EQ(a.frames, b.frames);
                   EXPECT_EQ(a.description, b.description); // without DICOM's padding
                 });
}

TEST(DicomReader, RefusesASliceNeitherAcrossNorAlongTheStack)
{
  const TemporaryFolder folder = test_folder();
  CineExamination exam = oblique_examination(3);
  const SliceGeometry& g = exam.short_axis[0].geometry;
  // Turned 45 degrees about its row from the stack.
  exam.long_axis[0] = slice({-170.0, -80.0, -60.0}, g.row, g.column + g.normal, 3, 4);
  write_dicom(exam, folder.path, "cine");
  try
  {
    read_cine_dicom(folder.path);
    FAIL() << "a slice at 45 degrees was accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("at 45 degrees to the short-axis stack"), std::string::npos)
        << e.what();
  }
}

TEST(DicomReader, RefusesASeriesOfOnePhaseOrOfAnotherNumberOfPhases)
{
  for (int phases : {1, 2})
  {
    const TemporaryFolder folder = test_folder();
    CineExamination exam = oblique_examination(3);
    exam.long_axis[0] = slice(exam.long_axis[0].geometry.point(12, 10), exam.long_axis[0].geometry.row,
                              exam.long_axis[0].geometry.column, phases, 5);
    write_dicom(exam, folder.path, "cine");
    try
    {
      read_cine_dicom(folder.path);
      FAIL() << "a slice of " << phases << " phases was accepted";
    }
    catch (const InputError& e)
    {
      const std::string expected = phases == 1 ? "one phase only" : "phases, the slice in";
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(NiftiWriter, TheReaderGetsBackTheGeometryTimesAndPixels)
{
  const TemporaryFolder folder = test_folder();
  const CineExamination written = oblique_examination(3);
  write_nifti(written, folder.path, "cine");
  const CineExamination read
      = read_cine_nifti({folder.path / "cine_sax.nii.gz", folder.path / "cine_lax_01.nii.gz"});
  ASSERT_EQ(read.short_axis.size(), 2u);
  ASSERT_EQ(read.long_axis.size(), 1u);
  // NIfTI keeps its geometry in single precision.
  compare_slices(read, written,
                 [](const CineSlice& a, const CineSlice& b)
                 {
                   expect_same_geometry(a.geometry, b.geometry, 1e-4, 1e-6);
                   ASSERT_EQ(a.phases(), b.phases());
                   // The times from the first phase's (NIfTI keeps the step only).
                   for (int p = 0; p < a.phases(); ++p)
                     EXPECT_NEAR(a.trigger_ms[p], b.trigger_ms[p] - b.trigger_ms[0], 1e-4);
                   EXPECT_EQ(a.frames, b.frames);
                 });
  // The stack's thickness is its spacing; the long-axis slice's its own.
  EXPECT_NEAR(read.short_axis[0].geometry.thickness, 17.7, 1e-5);
  EXPECT_NEAR(read.long_axis[0].geometry.thickness, 6, 1e-6);
}

TEST(NiftiReader, RefusesAMissingFileAndAFileThatIsNotNifti)
{
  const TemporaryFolder folder = test_folder();
  EXPECT_THROW(read_cine_nifti({folder.path / "none.nii.gz"}), InputError);
  {
    std::ofstream(folder.path / "notes.nii") << "not an image\n";
  }
  try
  {
    read_cine_nifti({folder.path / "notes.nii"});
    FAIL() << "a text file was read as NIfTI";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("notes.nii"), std::string::npos) << e.what();
  }
}
