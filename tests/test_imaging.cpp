// The images: pixel geometry, and the reading and segmentation of the shared
// cine examination against its README and its analyst's contours (skipped
// where the data is absent).
#include "geometry/affine_map.h"
#include "geometry/surface_triangles.h"
#include "imaging/blood_pools.h"
#include "imaging/cine_examination.h"
#include "imaging/cine_timing.h"
#include "imaging/guide_points.h"
#include "imaging/lv_cavity_image.h"
#include "imaging/patch_tracking.h"
#include "imaging/slice_edges.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
const std::filesystem::path data = HEART_TEST_DATA "/cine-patient1";
const std::filesystem::path dicom = data / "dicoms" / "patient1";
const std::filesystem::path contours = data / "guidepoints" / "default" / "patient1";

#define REQUIRE_DATA()                                                                             \
  if (!std::filesystem::is_directory(dicom))                                                      \
  GTEST_SKIP() << "no cine examination at " << dicom << " (set HEART_TEST_DATA when configuring)"

/// A slice of 48 x 16 pixels of 1 mm in the plane z = 0, one phase, whose
/// intensity is `column(i)` in column i.
CineSlice slice_of_columns(const std::function<float(int)>& column)
{
  CineSlice slice;
  SliceGeometry& g = slice.geometry;
  g.origin = {0, 0, 0}, g.row = {1, 0, 0}, g.column = {0, 1, 0}, g.normal = {0, 0, 1};
  g.spacing = {1, 1}, g.size = {48, 16}, g.thickness = 1;
  std::vector<float> frame(48 * 16);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 48; ++i)
      frame[i + 48 * j] = column(i);
  slice.frames = {frame};
  slice.trigger_ms = {0};
  return slice;
}

/// Area (mm^2) of the contour through the points of a slice, ordered by
/// angle about their centroid (a star-shaped closed contour).
double contour_area(const SliceGeometry& g, const std::vector<Vec3>& points)
{
  Vec3 c{0, 0, 0};
  for (const Vec3& p : points)
    c = c + (1.0 / points.size()) * p;
  std::vector<std::array<double, 3>> polar;
  for (const Vec3& p : points)
  {
    const double u = dot(p - c, g.row), w = dot(p - c, g.column);
    polar.push_back({std::atan2(w, u), u, w});
  }
  std::sort(polar.begin(), polar.end());
  double area = 0;
  for (std::size_t k = 0; k < polar.size(); ++k)
  {
    const auto& p = polar[k];
    const auto& q = polar[(k + 1) % polar.size()];
    area += p[1] * q[2] - q[1] * p[2];
  }
  return std::abs(area) / 2;
}

/// The examination, read once for the tests that use it.
const CineExamination& examination()
{
  static const CineExamination exam = read_cine_dicom(dicom);
  return exam;
}
} // namespace

TEST(SliceGeometry, PixelOfPointInvertsPointOfPixel)
{
  SliceGeometry g{{10, -5, 3}, normalised({1, 1, 0}), normalised({-1, 1, 1}), {}, {1.5, 2}, {64, 32}, 6};
  g.normal = cross(g.row, g.column);
  const Vec3 x = g.point(12.25, 7.5) + 2.0 * g.normal;
  const auto p = g.pixel(x);
  EXPECT_NEAR(p[0], 12.25, 1e-12);
  EXPECT_NEAR(p[1], 7.5, 1e-12);
  EXPECT_NEAR(p[2], 2.0, 1e-12);
}

TEST(AffineMap, NormalIsTheInverseTransposeImage)
{
  // A plane through 0 spanned by a, b maps to the plane spanned by M a, M b;
  // its normal must be orthogonal to both.
  const AffineMap m{{{{1.2, 0.3, -0.1}, {0.0, 0.8, 0.4}, {0.2, -0.5, 1.7}}}, {3, 4, 5}};
  const Vec3 a = normalised({1, 2, 0}), b = normalised({0, 1, 3});
  const Vec3 n = m.normal(normalised(cross(a, b)));
  EXPECT_NEAR(norm(n), 1, 1e-14);
  EXPECT_NEAR(dot(n, m.linear(a)), 0, 1e-14);
  EXPECT_NEAR(dot(n, m.linear(b)), 0, 1e-14);
}

TEST(SurfaceTriangles, DistanceToATriangleInEachVoronoiRegion)
{
  const std::vector<Triangle> t = {{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}};
  EXPECT_NEAR(distance_to_surface({0.5, 0.5, 3}, t), 3, 1e-14);           // face
  EXPECT_NEAR(distance_to_surface({-1, -1, 0}, t), std::sqrt(2.0), 1e-14); // vertex a
  EXPECT_NEAR(distance_to_surface({3, -1, 1}, t), std::sqrt(3.0), 1e-14);  // vertex b
  EXPECT_NEAR(distance_to_surface({-1, 3, -1}, t), std::sqrt(3.0), 1e-14); // vertex c
  EXPECT_NEAR(distance_to_surface({1, -2, 0}, t), 2, 1e-14);               // edge ab
  EXPECT_NEAR(distance_to_surface({-2, 1, 1}, t), std::sqrt(5.0), 1e-14);  // edge ac
  EXPECT_NEAR(distance_to_surface({2, 2, 0}, t), std::sqrt(2.0), 1e-14);   // edge bc
}

TEST(SurfaceTriangles, PlaneSectionOfATriangle)
{
  const std::vector<Triangle> t = {{{{0, 0, -1}, {2, 0, 1}, {0, 2, 1}}}};
  const auto s = plane_section(t, {0, 0, 0}, {0, 0, 1});
  ASSERT_EQ(s.size(), 1u);
  // The plane z = 0 halves the edges from the lowest vertex.
  const Vec3 a = s[0][0], b = s[0][1];
  EXPECT_NEAR(std::min(a[0], b[0]), 0, 1e-14);
  EXPECT_NEAR(std::max(a[0], b[0]), 1, 1e-14);
  EXPECT_NEAR(a[2], 0, 1e-14);
  EXPECT_NEAR(norm(a - b), std::sqrt(2.0), 1e-14);
}

TEST(SurfaceTriangles, TrianglesSharingAnEdgeCutItAtTheSamePoint)
{
  // The edge (a, b) runs a -> b in one triangle and b -> a in the other.
  const Vec3 a = {0.1, 0.3, -0.7}, b = {1.3, 0.2, 0.9};
  const std::vector<Triangle> t = {{{a, b, {0, 2, 1}}}, {{b, a, {2, -1, -1}}}};
  const auto s = plane_section(t, {0, 0, 0.0123}, normalised({0.1, 0.2, 1}));
  ASSERT_EQ(s.size(), 2u);
  int shared = 0;
  for (const Vec3& p : s[0])
    for (const Vec3& q : s[1])
      shared += p == q; // bitwise: the sections close
  EXPECT_EQ(shared, 1);
}

TEST(SliceEdges, SteepestChangeIsTheBlurredStepItself)
{
  // A step from 80 to 300 between columns 20 and 21 (1 mm pixels), blurred
  // by a Gaussian of 1.5 mm: the level 278 is crossed at 20.5 + 1.5
  // Phi^-1((278 - 80) / 220) = 22.42 mm, the steepest change is the step.
  const SliceEdges edges(slice_of_columns([](int i) { return i <= 20 ? 80 : 300; }), 0, 1.5);
  const Vec3 x = {12, 8, 0}, along = {1, 0, 0};
  const auto crossing = edges.crossing(x, along, 15, 278, true);
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(12 + *crossing, 22.42, 0.3);
  EXPECT_NEAR(12 + edges.steepest(x, along, *crossing, 3, true), 20.5, 0.125);
  // Falling the other way, from the bright side.
  const Vec3 y = {30, 8, 0};
  EXPECT_NEAR(30 - edges.steepest(y, -1.0 * along, 30 - 22.42, 3, false), 20.5, 0.125);
  // From anywhere along the row. The bilinear image changes at one rate
  // across a pixel, so that the steepest quarter-pixel steps are a run of
  // equal ones: their middle is the edge to within half a step, with no
  // bias (their first would put it a quarter of a pixel back on average).
  double bias = 0;
  const int starts = 40;
  for (int k = 0; k < starts; ++k)
  {
    const double start = 10 + k / double(starts);
    const double error = start + edges.steepest({start, 8, 0}, along, 21 - start, 2, true) - 20.5;
    EXPECT_LE(std::abs(error), 0.125 + 1e-9) << "from " << start;
    bias += error / starts;
  }
  EXPECT_NEAR(bias, 0, 0.01);
}

TEST(SliceEdges, ThinWallsOuterEdgeIsItsOwnNotTheInnerOnesTail)
{
  // The RV free wall across a row (1 mm pixels): blood 300 up to column 20,
  // wall 80 over columns 21-24 (4 mm), background 30 beyond, blurred by a
  // Gaussian of 1.2 mm. From wall to background the blurred intensity falls
  // fastest at 24.5 - 0.084 mm (the maximum near 24.5 of 220 phi((x -
  // 20.5) / 1.2) + 50 phi((x - 24.5) / 1.2)), and halfway, 55, near 24.5.
  // Within 2 mm of there, the drop from blood to wall, 4.4 times larger,
  // falls faster still at 22.5 mm than the outer edge does at its peak.
  const SliceEdges edges(slice_of_columns([](int i) { return i <= 20 ? 300 : i <= 24 ? 80 : 30; }),
                         0, 1.2);
  const Vec3 x = {23, 8, 0}, outwards = {1, 0, 0};
  const auto crossing = edges.crossing(x, outwards, 8, 55, false);
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(23 + *crossing, 24.5, 0.25);
  EXPECT_NEAR(23 + edges.steepest(x, outwards, *crossing, 2, false), 24.5 - 0.084, 0.125);
}

TEST(LvCavityImage, ThePapillaryMusclesEdgeGivesWayToTheWalls)
{
  // Along a row (1 mm pixels): the LV wall (80) up to column 5, blood (300)
  // over 6-8, a papillary muscle (80) over 9-13, then the cavity's blood.
  // The pool (its convex hull) holds the muscle. From a node in the muscle,
  // searching into the cavity (+x) for the wall's rise to blood, the image
  // gives the muscle's far side (13.5 mm) first; with the muscle painted as
  // blood, the wall's (5.5 mm, the middle of the blurred step), and the wall
  // keeps its intensity.
  const CineSlice slice = slice_of_columns(
      [](int i) { return i <= 5 ? 80 : i <= 8 ? 300 : i <= 13 ? 80 : 300; });
  const SliceGeometry& g = slice.geometry;
  std::vector<std::uint8_t> labels(slice.frames[0].size(), no_pool);
  for (std::size_t k = 0; k < labels.size(); ++k)
    if (k % g.size[0] >= 6)
      labels[k] = lv_pool;
  IntensityMixture classes{};
  classes.mean = {30, 80, 300}, classes.blood_threshold = 190;
  const std::vector<float> cavity = lv_cavity_image(g, slice.frames[0], labels, classes);
  for (std::size_t k = 0; k < labels.size(); ++k)
    EXPECT_EQ(cavity[k], k % g.size[0] <= 5 ? 80.0f : 300.0f) << "pixel " << k;

  const Vec3 node = {11.5, 8, 0}, into_cavity = {1, 0, 0};
  const auto muscle = SliceEdges(slice, 0, 0.5).crossing(node, into_cavity, 8, 190, true);
  const auto wall = SliceEdges(g, cavity, 0.5).crossing(node, into_cavity, 8, 190, true);
  ASSERT_TRUE(muscle && wall);
  EXPECT_NEAR(node[0] + *muscle, 13.5, 0.125);
  EXPECT_NEAR(node[0] + *wall, 5.5, 0.125);
}

TEST(GuidePoints, MoveWithTheSliceTheyWereDrawnOn)
{
  // Two parallel slices 10 mm apart, 6 mm thick; the first corrected by
  // (1, -2, 0) in its plane, the second by (0, 3, 0). A point within 3 mm
  // of a plane moves with that slice; one 5 mm from both stays.
  SliceGeometry a{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1}, {64, 64}, 6};
  SliceGeometry b = a;
  b.origin = {0, 0, 10};
  std::vector<SliceGeometry> corrected = {a, b};
  corrected[0].origin = corrected[0].origin + Vec3{1, -2, 0};
  corrected[1].origin = corrected[1].origin + Vec3{0, 3, 0};
  GuidePoints points;
  points.surface[0] = {{5, 5, 0.5}, {7, 1, 9}, {3, 3, 5}};
  points.slice[0] = {1, 2, 1};
  const GuidePoints moved = moved_with_slices(points, {a, b}, corrected);
  const std::vector<Vec3> expected = {{6, 3, 0.5}, {7, 4, 9}, {3, 3, 5}};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_LT(norm(moved.surface[0][i] - expected[i]), 1e-12) << "point " << i;
  EXPECT_EQ(moved.slice[0], points.slice[0]);
}

TEST(PatchTracking, RecoversAKnownInPlaneMotion)
{
  // Smooth blobs on an oblique slice of unequal pixel sides, moved between
  // the two phases by D in its plane: the match is D, to a tenth of a pixel.
  CineSlice slice;
  SliceGeometry& g = slice.geometry;
  const double c = std::cos(0.5), s = std::sin(0.5);
  g.origin = {-30, 12, 5}, g.row = {c, s, 0}, g.column = {0, 0, 1}, g.normal = cross(g.row, g.column);
  g.spacing = {1.4, 1.2}, g.size = {64, 72}, g.thickness = 6;
  const std::array<std::array<double, 3>, 5> blobs = {{{20, 30, 300}, {34, 40, 200}, {26, 50, 250},
                                                       {44, 26, 150}, {50, 52, 220}}};
  const Vec3 D = 2.3 * g.row - 1.7 * g.column;
  const auto image = [&](const Vec3& shift)
  {
    std::vector<float> frame(g.size[0] * g.size[1]);
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
      {
        const Vec3 x = g.point(i, j) - shift;
        double v = 30;
        for (const auto& [u, w, a] : blobs)
        {
          const Vec3 r = x - g.point(u / g.spacing[0], w / g.spacing[1]);
          v += a * std::exp(-dot(r, r) / (2 * 3.0 * 3.0));
        }
        frame[i + g.size[0] * j] = static_cast<float>(v);
      }
    return frame;
  };
  slice.frames = {image({0, 0, 0}), image(D), std::vector<float>(g.size[0] * g.size[1], 80.f)};
  slice.trigger_ms = {0, 40, 80};
  // A point 2 mm off the plane: its projection is matched.
  const Vec3 x = g.point(34 / 1.4, 40 / 1.2) + 2.0 * g.normal;
  const auto forwards = match_patch(slice, 0, 1, x, 16, 5, 0.9);
  ASSERT_TRUE(forwards);
  EXPECT_LT(norm(*forwards - D), 0.12) << norm(*forwards - D);
  EXPECT_NEAR(dot(*forwards, g.normal), 0, 1e-12);
  const auto backwards = match_patch(slice, 1, 0, x + D, 16, 5, 0.9);
  ASSERT_TRUE(backwards);
  EXPECT_LT(norm(*backwards + D), 0.12);
  // A motion beyond the search (1.6 and 1.4 pixels, searched within one) is
  // no match, however low the correlation asked: the best lies outside.
  EXPECT_FALSE(match_patch(slice, 0, 1, x, 16, 1.0, -1));
  // Nothing to match in a uniform image, nor beyond it.
  EXPECT_FALSE(match_patch(slice, 0, 2, x, 16, 5, 0.9));
  EXPECT_FALSE(match_patch(slice, 0, 1, g.point(2, 2), 16, 5, 0.9));
}

TEST(SharedExamination, ReadsAsItsReadmeDescribes)
{
  REQUIRE_DATA();
  const CineExamination& exam = examination();
  ASSERT_EQ(exam.short_axis.size(), 6u);
  ASSERT_EQ(exam.long_axis.size(), 5u);
  EXPECT_EQ(exam.phases(), 25);
  for (const auto* slices : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& s : *slices)
    {
      EXPECT_EQ(s.phases(), 25);
      EXPECT_NEAR(s.geometry.spacing[0], 1.40625, 1e-6);
      EXPECT_NEAR(s.geometry.spacing[1], 1.40625, 1e-6);
      EXPECT_NEAR(s.geometry.thickness, 6, 1e-6);
      EXPECT_EQ(s.geometry.size[0] * s.geometry.size[1], 208 * 256);
      EXPECT_NEAR(dot(s.geometry.row, s.geometry.column), 0, 1e-4);
      EXPECT_TRUE(std::is_sorted(s.trigger_ms.begin(), s.trigger_ms.end()));
      // 25 phases over about 830 ms.
      EXPECT_GT(s.trigger_ms.back(), 740);
      EXPECT_LT(s.trigger_ms.back(), 940);
    }
  for (std::size_t k = 1; k < exam.short_axis.size(); ++k)
    EXPECT_NEAR(dot(exam.short_axis[k].geometry.origin - exam.short_axis[k - 1].geometry.origin,
                    exam.short_axis_normal),
                17.7, 0.05);
}

TEST(SharedExamination, EndDiastolicLvPoolsMatchTheAnalystsContours)
{
  REQUIRE_DATA();
  const CineExamination& exam = examination();
  const BloodPools pools = segment_blood_pools(exam);
  const GuidePoints reference = read_guide_points(contours, 0);
  const auto& endo = reference.surface[static_cast<int>(HeartSurface::lv_endocardium)];
  double ours = 0, theirs = 0;
  int compared = 0;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.short_axis[k].geometry;
    std::vector<Vec3> on_slice;
    for (const Vec3& x : endo)
      if (std::abs(g.pixel(x)[2]) < 1)
        on_slice.push_back(x);
    const double area = pools.short_axis[k].lv_area_mm2[0];
    if (on_slice.size() < 3)
    {
      // No contour above the base: no LV pool there either.
      EXPECT_EQ(area, 0) << "short-axis slice " << k;
      continue;
    }
    const double analyst = contour_area(g, on_slice);
    EXPECT_NEAR(area, analyst, 0.12 * analyst) << "short-axis slice " << k;
    ours += area, theirs += analyst, ++compared;
  }
  EXPECT_EQ(compared, 5);
  // The summed areas are the disc-summation end-diastolic volume.
  EXPECT_NEAR(ours, theirs, 0.06 * theirs);
}

TEST(SharedExamination, LongAxisPoolsEdgesLieOnTheAnalystsContours)
{
  // On the long-axis slices the LV, the RV and the atria touch through thin
  // septa and open valves (on the 4-chamber view the LV's bright region
  // holds the RV's); split by the short-axis pools, each pool's edge must lie
  // where the analyst drew that ventricle's endocardium.
  REQUIRE_DATA();
  const CineExamination& exam = examination();
  const BloodPools pools = segment_blood_pools(exam);
  const GuidePoints reference = read_guide_points(contours, 0);
  for (const auto& [label, surface] : {std::pair{lv_pool, HeartSurface::lv_endocardium},
                                       std::pair{rv_pool, HeartSurface::rv_endocardium}})
  {
    double sum = 0;
    int points = 0;
    for (const CineSlice& slice : exam.long_axis)
    {
      const SliceGeometry& g = slice.geometry;
      const std::vector<Vec3> edge = pool_edge(g, long_axis_pools(exam, slice, pools, 0), label);
      double slice_sum = 0;
      int slice_points = 0;
      for (const Vec3& x : reference.surface[static_cast<int>(surface)])
        if (std::abs(g.pixel(x)[2]) < 1 && !edge.empty())
        {
          double nearest = std::numeric_limits<double>::max();
          for (const Vec3& e : edge)
            nearest = std::min(nearest, norm(x - e));
          slice_sum += nearest, ++slice_points;
        }
      if (slice_points > 0)
        std::cout << name(surface) << " on " << slice.source << ": " << slice_points
                  << " points, " << slice_sum / slice_points << " mm from the pool's edge\n";
      sum += slice_sum, points += slice_points;
    }
    ASSERT_GT(points, 100) << name(surface);
    std::cout << name(surface) << ": " << sum / points << " mm\n";
    // Within a pixel of the LV's edge, and two of the RV's, whose
    // trabeculae and open tricuspid valve blur it.
    const double pixel = exam.long_axis.front().geometry.spacing[0];
    EXPECT_LT(sum / points, (label == lv_pool ? 1 : 2) * pixel) << name(surface);
  }
}

TEST(AffineMap, InverseUndoesTheMap)
{
  const AffineMap m{{{{1.2, 0.3, -0.1}, {0.0, 0.8, 0.4}, {0.2, -0.5, 1.7}}}, {3, 4, 5}};
  const Vec3 x = {0.7, -2.0, 11.0};
  const Vec3 y = m.inverse()(m(x));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(y[i], x[i], 1e-13);
}

TEST(AffineMap, AfterIsTheComposition)
{
  const AffineMap a{{{{1.2, 0.3, -0.1}, {0.0, 0.8, 0.4}, {0.2, -0.5, 1.7}}}, {3, 4, 5}};
  const AffineMap b{{{{0.9, -0.2, 0.0}, {0.1, 1.1, 0.3}, {0.0, 0.4, 1.0}}}, {-1, 2, 0.5}};
  const Vec3 x = {0.7, -2.0, 11.0};
  const Vec3 composed = a.after(b)(x), one_then_other = a(b(x));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(composed[i], one_then_other[i], 1e-13);
  // det(AB) = det(A) det(B), a product of closed-form 3x3 determinants.
  EXPECT_NEAR(a.after(b).determinant(), a.determinant() * b.determinant(), 1e-13);
}

namespace
{
/// A slice of `phases` phases spread evenly over a cycle of `cycle_ms`
/// (retrospective gating), which records it as its NominalInterval or not.
CineSlice gated_slice(int phases, double cycle_ms, bool recorded)
{
  CineSlice s;
  for (int p = 0; p < phases; ++p)
  {
    s.trigger_ms.push_back(p * cycle_ms / phases);
    s.frames.emplace_back();
  }
  s.cycle_ms = recorded ? cycle_ms : NAN;
  return s;
}
} // namespace

TEST(CineTiming, TheBeatReachesEveryPhaseOfTwoSlicesOfTheirOwnCycles)
{
  // Slices of 800 and 900 ms cycles, 25 phases: the mean phase k is at
  // 34 k ms, the frame 34 ms in 7 steps of 34/7 ms, the cycle 850 ms (175 steps).
  CineExamination exam;
  exam.short_axis = {gated_slice(25, 800, true), gated_slice(25, 900, true)};
  const CineTiming timing = cine_timing(exam, 5.0);
  EXPECT_NEAR(timing.frame_ms, 34.0, 1e-12);
  EXPECT_EQ(timing.steps_per_frame, 7);
  EXPECT_NEAR(timing.dt_ms, 34.0 / 7, 1e-12);
  EXPECT_NEAR(timing.cycle_ms, 850.0, 1e-12);
  EXPECT_NEAR(timing.period_ms, 850.0, 1e-9);
  ASSERT_EQ(timing.phase_ms.size(), 25u);
  for (int k = 0; k < 25; ++k)
    EXPECT_NEAR(timing.phase_ms[k], 34.0 * k, 1e-9);
  EXPECT_LT(timing.off_grid_ms, 1e-9);
}

TEST(CineTiming, WithoutARecordedCycleThePhasesCoverIt)
{
  CineExamination exam;
  exam.short_axis = {gated_slice(20, 1000, false)};
  const CineTiming timing = cine_timing(exam, 10.0);
  EXPECT_EQ(timing.steps_per_frame, 5); // a frame of 50 ms in steps of at most 10
  EXPECT_NEAR(timing.cycle_ms, 1000.0, 1e-9);
  // A recorded cycle shorter than the phases' span is not believed.
  exam.short_axis.front().cycle_ms = 900;
  EXPECT_NEAR(cine_timing(exam, 10.0).cycle_ms, 1000.0, 1e-9);
}

