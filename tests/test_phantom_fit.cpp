// The fit of the generic heart to a cine phantom rendered from its own
// ellipsoids by a known map (ellipsoid_phantom.h): the truth is exact,
// so the fitted surfaces' distance to it is the fit's error.
#include "fitting/deformable_fit.h"
#include "fitting/guide_point_fit.h"
#include "fitting/pull_spreading.h"
#include "geometry/cavity_volumes.h"
#include "geometry/mapped_heart.h"
#include "geometry/surface_triangles.h"
#include "imaging/blood_pools.h"
#include "imaging/heart_placement.h"
#include "imaging/rv_orientation.h"
#include "imaging/rv_width.h"
#include "io/units.h"
#include "ellipsoid_phantom.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace heart;

namespace
{
/// A rotation by 40 degrees about (1, 2, 3), a scale of 1.1 and a shift.
constexpr double scale = 1.1;
AffineMap patient_map()
{
  const Vec3 k = normalised({1, 2, 3});
  const double c = std::cos(40 * M_PI / 180), s = std::sin(40 * M_PI / 180);
  AffineMap m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      // Rodrigues: c I + s [k]x + (1 - c) k k^T.
      const double cross_ij = i == j ? 0 : ((j == (i + 1) % 3) ? -k[(i + 2) % 3] : k[(i + 1) % 3]);
      m.matrix[i][j] = scale * ((i == j ? c : 0) + s * cross_ij + (1 - c) * k[i] * k[j]);
    }
  m.offset = {-40, 25, 110};
  return m;
}

/// Distance (mm, to first order) from x to the truth's ellipsoid e.
double distance_to(const Ellipsoid& e, const AffineMap& to_generic, const Vec3& x)
{
  const Vec3 p = to_generic(x);
  Vec3 gradient;
  for (int i = 0; i < 3; ++i)
    gradient[i] = (p[i] - e.centre[i]) / (e.semi_axes[i] * e.semi_axes[i] * e.rho(p));
  return scale * std::abs(e.rho(p) - 1) / norm(gradient);
}

/// Mean distance of the LV endocardium's vertices below the base to the truth.
double lv_endocardium_error(const HeartModel& model, const GenericAnatomy& truth,
                            const AffineMap& to_generic)
{
  double sum = 0;
  int count = 0;
  for (const Triangle& t : surface_triangles(model, HeartSurface::lv_endocardium))
    for (const Vec3& x : t)
      if (to_generic(x)[2] < truth.base_z - 2)
        sum += distance_to(truth.lv_endo, to_generic, x), ++count;
  return sum / count;
}
/// A phantom of `truth` carried by patient_map(), its pools, and the
/// placement of `generic` in it.
struct PlacedPhantom
{
  PhantomOptions options;
  CineExamination exam;
  BloodPools pools;
  HeartPlacement placement;
};
PlacedPhantom placed_phantom(const GenericAnatomy& truth, const GenericAnatomy& generic)
{
  PlacedPhantom p;
  p.options.map = patient_map();
  p.exam = render_phantom(truth, p.options);
  p.pools = segment_blood_pools(p.exam);
  p.placement = place_heart(
      p.exam, p.pools, 0,
      {generic.lv_endo.semi_axes[0], generic.lv_endo.semi_axes[2], generic.base_z},
      Config().real("fit.edge_window_mm"));
  return p;
}
/// `p`'s examination and pools with one more short-axis slice, as a slice
/// beyond the LV's base shows the RV's outflow tract: a copy of the most
/// basal one moved onto the placed heart's base plane, 1e-6 generic mm
/// below it, where every pixel is the RV's pool and none the LV's.
std::pair<CineExamination, BloodPools> with_outflow_slice(const PlacedPhantom& p, double base_z)
{
  CineExamination exam = p.exam;
  BloodPools pools = p.pools;
  const AffineMap to_generic = p.placement.map.inverse();
  const auto basal = std::max_element(
      exam.short_axis.begin(), exam.short_axis.end(), [&](const CineSlice& a, const CineSlice& b)
      { return to_generic(a.geometry.origin)[2] < to_generic(b.geometry.origin)[2]; });
  CineSlice outflow = *basal;
  SliceGeometry& g = outflow.geometry;
  const double height = to_generic(g.origin)[2], per_mm = to_generic.linear(g.normal)[2];
  g.origin = g.origin + ((base_z - 1e-6 - height) / per_mm) * g.normal;
  const SlicePools& basal_pools = pools.short_axis[basal - exam.short_axis.begin()];
  SlicePools outflow_pools = basal_pools;
  for (std::size_t phase = 0; phase < outflow_pools.labels.size(); ++phase)
  {
    std::fill(outflow_pools.labels[phase].begin(), outflow_pools.labels[phase].end(), rv_pool);
    outflow_pools.lv_area_mm2[phase] = 0;
    outflow_pools.rv_area_mm2[phase] = g.size[0] * g.size[1] * g.spacing[0] * g.spacing[1];
  }
  exam.short_axis.push_back(outflow);
  pools.short_axis.push_back(outflow_pools);
  return {exam, pools};
}

/// The placement made 8 % too narrow and moved 2 mm towards the RV: what a
/// deformable model must correct.
AffineMap perturbed(const HeartPlacement& placement)
{
  AffineMap start = placement.map;
  for (auto& row : start.matrix)
    for (int j = 0; j < 2; ++j)
      row[j] *= 0.92;
  start.offset = start.offset + 2.0 * placement.rv_direction;
  return start;
}
} // namespace

TEST(PhantomFit, PlacementAndDeformableModelRecoverTheLvOfAKnownMap)
{
  const Config config;
  const GenericAnatomy anatomy = GenericAnatomy::from_config(config);
  const auto [phantom, exam, pools, placement] = placed_phantom(anatomy, anatomy);

  HeartModel model = build_heart_model(MPI_COMM_WORLD, anatomy, 5.0, -60, 60);
  model.mesh->topology_mutable().create_connectivity(2, 3);
  const AffineMap to_generic = phantom.map.inverse();
  // The placement: the known scale, and the LV endocardium within half a pixel.
  EXPECT_NEAR(placement.radius, scale * anatomy.lv_endo.semi_axes[0], 0.02 * placement.radius);
  map_heart_model(model, placement.map, -60, 60);
  const double placed = lv_endocardium_error(model, anatomy, to_generic);
  EXPECT_LT(placed, 0.5 * phantom.pixel_mm);

  // The deformable model must correct what a placement leaves: here the
  // placement made 8 % too narrow and moved 2 mm sideways.
  HeartModel off = build_heart_model(MPI_COMM_WORLD, anatomy, 5.0, -60, 60);
  off.mesh->topology_mutable().create_connectivity(2, 3);
  map_heart_model(off, perturbed(placement), -60, 60);
  const double before = lv_endocardium_error(off, anatomy, to_generic);
  EXPECT_GT(before, 1.5);
  DeformableFit deform(off, DeformableFitOptions::from_config(config));
  deform.fit(exam, pools, 0, config.integer("fit.iterations"));
  const double fitted = lv_endocardium_error(off, anatomy, to_generic);
  std::cout << "LV endocardium to the truth: " << placed << " mm placed, " << before
            << " mm off, " << fitted << " mm fitted from there\n";
  EXPECT_LT(fitted, 0.5 * phantom.pixel_mm);

  const double truth_ml = anatomy.lv_cavity_volume() * std::pow(scale, 3) * 1e-3;
  const double fitted_ml = measure_volumes(off).lv_cavity / units::ml;
  std::cout << "LV cavity " << fitted_ml << " ml, truth " << truth_ml << " ml\n";
  EXPECT_NEAR(fitted_ml, truth_ml, 0.03 * truth_ml);
}

TEST(GuidePointFit, SurfacesComeOntoAnAnalystsContoursOfAKnownHeart)
{
  // The "analyst" draws the truth's four surfaces exactly where the
  // phantom's slices cut them (a finer mesh of the truth, carried by the
  // known map); the model starts 8 % too narrow and 2 mm off, as above, and
  // sees no image edges.
  Config config;
  config.set_text("fit.forces", "\"guide-points\"");
  config.set_text("fit.iterations", "150"); // a guide-point fit converges more slowly
  const GenericAnatomy anatomy = GenericAnatomy::from_config(config);
  const auto [phantom, exam, pools, placement] = placed_phantom(anatomy, anatomy);
  HeartModel truth = build_heart_model(MPI_COMM_WORLD, anatomy, 3.0, -60, 60);
  truth.mesh->topology_mutable().create_connectivity(2, 3);
  map_heart_model(truth, phantom.map, -60, 60);
  GuidePoints drawn;
  for (HeartSurface s : heart_surfaces)
  {
    const std::vector<Triangle> surface = surface_triangles(truth, s);
    for (const auto* slices : {&exam.short_axis, &exam.long_axis})
      for (const CineSlice& slice : *slices)
        for (const auto& [a, b] : plane_section(surface, slice.geometry.origin, slice.geometry.normal))
          drawn.surface[static_cast<int>(s)].push_back(0.5 * (a + b));
    drawn.slice[static_cast<int>(s)].assign(drawn.surface[static_cast<int>(s)].size(), 0);
    ASSERT_GT(drawn.surface[static_cast<int>(s)].size(), 100u) << name(s);
  }

  HeartModel model = build_heart_model(MPI_COMM_WORLD, anatomy, 5.0, -60, 60);
  model.mesh->topology_mutable().create_connectivity(2, 3);
  map_heart_model(model, perturbed(placement), -60, 60);
  const AffineMap to_generic = phantom.map.inverse();
  const double before = lv_endocardium_error(model, anatomy, to_generic);
  EXPECT_GT(before, 1.5);
  const DeformableFitOptions options = DeformableFitOptions::from_config(config);
  ASSERT_FALSE(options.image_edges);
  DeformableFit deform(model, options);
  const auto [points_before, points_after] = fit_to_guide_points(deform, model, exam, 0, drawn, options);
  const double fitted = lv_endocardium_error(model, anatomy, to_generic);
  std::cout << "guide points " << points_before << " mm from the surfaces, then " << points_after
            << "; LV endocardium to the truth " << before << " mm, then " << fitted << " mm\n";
  // The points come onto the surfaces to within a quarter pixel (a 5 mm
  // facet's sag on these ellipsoids, h^2 / 8 R, is about 0.1 mm), and the LV
  // endocardium, between the slices too, within the half pixel the image
  // fit is held to above.
  EXPECT_LT(points_after, 0.25 * phantom.pixel_mm);
  EXPECT_LT(fitted, 0.5 * phantom.pixel_mm);
}

TEST(PhantomFit, RvWidthOfTheGenericHeartMatchesTheRvPools)
{
  // The phantom's RV is 26 mm wide (semi-axis), the generic heart's 34 mm:
  // the pools must give back the phantom's to half a pixel (0.75 mm, 0.68
  // generic mm at the phantom's scale).
  Config narrow;
  narrow.set_text("geometry.rv_endo_tangential_mm", "26");
  narrow.set_text("geometry.rv_epi_tangential_mm", "30");
  const GenericAnatomy truth = GenericAnatomy::from_config(narrow);
  const GenericAnatomy generic = GenericAnatomy::from_config(Config());
  const PlacedPhantom placed = placed_phantom(truth, generic);
  const auto& [phantom, exam, pools, placement] = placed;
  const RvWidthFit fit = fit_rv_width(exam, pools, 0, placement.map, *generic.rv_endo,
                                      generic.lv_epi);
  std::cout << "RV width " << fit.tangential_mm << " mm (truth 26), misfit "
            << fit.misfit_generic_mm2 << " mm^2 with the generic width, " << fit.misfit_mm2
            << " mm^2 fitted\n";
  EXPECT_NEAR(fit.tangential_mm, 26.0, 0.5 * phantom.pixel_mm / scale);
  EXPECT_LT(fit.misfit_mm2, fit.misfit_generic_mm2);
  EXPECT_FALSE(fit.at_bound);

  // A slice beyond the LV's base (no LV pool) on the base plane, all RV pool,
  // is not the model's to cover: it is not compared, and the fit and its
  // misfit stay as they are.
  const auto [outflow_exam, outflow_pools] = with_outflow_slice(placed, generic.base_z);
  const RvWidthFit outflow = fit_rv_width(outflow_exam, outflow_pools, 0, placement.map,
                                          *generic.rv_endo, generic.lv_epi);
  EXPECT_EQ(outflow.tangential_mm, fit.tangential_mm);
  EXPECT_EQ(outflow.misfit_mm2, fit.misfit_mm2);

  // An RV wider than the widths tried (up to 51 mm) is reported as such.
  Config wide;
  wide.set_text("geometry.rv_endo_tangential_mm", "56");
  wide.set_text("geometry.rv_epi_tangential_mm", "60");
  const auto [wide_phantom, wide_exam, wide_pools, wide_placement]
      = placed_phantom(GenericAnatomy::from_config(wide), generic);
  const RvWidthFit at_bound = fit_rv_width(wide_exam, wide_pools, 0, wide_placement.map,
                                           *generic.rv_endo, generic.lv_epi);
  EXPECT_TRUE(at_bound.at_bound) << "width " << at_bound.tangential_mm << " mm";
}

TEST(PhantomFit, RvOrientationOfTheGenericHeartMatchesTheRvPools)
{
  // The phantom's RV 26 mm wide, untilted and then tilted by 20 degrees, from
  // the generic heart's 34 mm: the tilt is found to the degree the fit tries,
  // the width to half a pixel (0.68 generic mm), and the pools' edge lies
  // within half a pixel of the fitted RV. (The placement turns the heart
  // towards the RV pools' mean direction, which the tilt moves; the fit's
  // turn takes that back.)
  const GenericAnatomy generic = GenericAnatomy::from_config(Config());
  for (const double tilt : {0.0, 20.0})
  {
    Config narrow;
    narrow.set_text("geometry.rv_endo_tangential_mm", "26");
    narrow.set_text("geometry.rv_epi_tangential_mm", "30");
    narrow.set_text("geometry.rv_tilt_deg", std::to_string(tilt));
    const PlacedPhantom placed = placed_phantom(GenericAnatomy::from_config(narrow), generic);
    const auto& [phantom, exam, pools, placement] = placed;
    const RvOrientationFit fit = fit_rv_orientation(exam, pools, 0, placement.map,
                                                    *generic.rv_endo, generic.lv_epi);
    std::cout << "RV tilted by " << fit.tilt_deg << " degrees (truth " << tilt
              << "), the heart turned by " << fit.turn_deg << ", " << fit.tangential_mm
              << " mm wide (truth 26); the pools' edge " << fit.misfit_mm << " mm from it\n";
    EXPECT_NEAR(fit.tilt_deg, tilt, 1.0);
    EXPECT_NEAR(fit.tangential_mm, 26.0, 0.5 * phantom.pixel_mm / scale);
    EXPECT_LT(fit.misfit_mm, 0.5 * phantom.pixel_mm);
    EXPECT_FALSE(fit.width_at_bound || fit.turn_at_bound || fit.tilt_at_bound);
    if (tilt == 0)
      EXPECT_NEAR(fit.turn_deg, 0.0, 1.0);

    // A slice beyond the LV's base (see the width's test) leaves the fit as it is.
    const auto [outflow_exam, outflow_pools] = with_outflow_slice(placed, generic.base_z);
    const RvOrientationFit outflow = fit_rv_orientation(outflow_exam, outflow_pools, 0,
                                                        placement.map, *generic.rv_endo,
                                                        generic.lv_epi);
    EXPECT_EQ(outflow.tangential_mm, fit.tangential_mm);
    EXPECT_EQ(outflow.turn_deg, fit.turn_deg);
    EXPECT_EQ(outflow.tilt_deg, fit.tilt_deg);
  }
}

TEST(PhantomFit, LongAxisPoolsAreTheCavitiesSections)
{
  // The pools of the phantom's long-axis slices, split by its short-axis
  // pools, against the true cavities' sections at the pixels' centres, as a
  // Dice overlap: at end-diastole, and at the most contracted phase, where
  // the short-axis pools (the seeds) miss the RV's apical crescent, thinner
  // there than the opening's three pixels, so that only the LV is asked.
  const GenericAnatomy truth = GenericAnatomy::from_config(Config());
  const auto [phantom, exam, pools, placement] = placed_phantom(truth, truth);
  const AffineMap to_generic = phantom.map.inverse();
  for (const int phase : {0, phantom.phases / 2})
  {
    const GenericAnatomy shape = phantom_anatomy(truth, phantom, phase);
    for (const CineSlice& slice : exam.long_axis)
    {
      const SliceGeometry& g = slice.geometry;
      const std::vector<std::uint8_t> labels = long_axis_pools(exam, slice, pools, phase);
      std::array<double, 3> both{}, found{}, true_pixels{};
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i)
        {
          const Vec3 p = to_generic(g.point(i, j));
          const bool below = p[2] < shape.base_z;
          const int cavity = below && shape.lv_endo.rho(p) < 1 ? lv_pool
                             : below && shape.rv_endo->rho(p) < 1 && shape.lv_epi.rho(p) > 1
                                 ? rv_pool
                                 : no_pool;
          const int label = labels[i + j * g.size[0]];
          ++found[label], ++true_pixels[cavity];
          if (label == cavity)
            ++both[label];
        }
      for (const int pool : {lv_pool, rv_pool})
      {
        if (true_pixels[pool] == 0)
          continue;
        const double dice = 2 * both[pool] / (found[pool] + true_pixels[pool]);
        std::cout << "phase " << phase << ", pool " << pool << ": Dice " << dice << " ("
                  << true_pixels[pool] << " true pixels)\n";
        if (true_pixels[pool] > 100 && (phase == 0 || pool == lv_pool))
          EXPECT_GT(dice, 0.95) << "phase " << phase << ", pool " << pool;
      }
    }
  }
}

TEST(PullSpreading, GapsTakeTheGaussianMeanOfThePullsFacingTheirWay)
{
  // Two pulls 10 mm apart on a surface facing +y, and one on the far side
  // of a thin cavity (facing -y), spread with a standard deviation of 4 mm.
  const Vec3 up = {0, 1, 0}, down = {0, -1, 0};
  const std::vector<SurfacePull> pulls = {{{{0, 0, 0}, up}, {1, 0, 0}},
                                          {{{10, 0, 0}, up}, {3, 0, 0}},
                                          {{{5, 2, 0}, down}, {0, 100, 0}}};
  const std::vector<SurfacePoint> gaps
      = {{{5, 0, 0}, up}, {{2, 0, 0}, up}, {{5, 0, 0}, down}, {{-13, 0, 0}, up}};
  const auto spread = spread_pulls(pulls, gaps, 4, MPI_COMM_SELF);
  ASSERT_EQ(spread.size(), 4u);
  // Midway: the mean of the two, the far side's pull left out.
  ASSERT_TRUE(spread[0]);
  EXPECT_NEAR(norm(*spread[0] - Vec3{2, 0, 0}), 0, 1e-14);
  // 2 and 8 mm from them: weights exp(-r^2 / 32).
  const double a = std::exp(-4.0 / 32), b = std::exp(-64.0 / 32);
  ASSERT_TRUE(spread[1]);
  EXPECT_NEAR((*spread[1])[0], (a * 1 + b * 3) / (a + b), 1e-14);
  // Facing the other way: the far side's pull alone.
  ASSERT_TRUE(spread[2]);
  EXPECT_NEAR(norm(*spread[2] - Vec3{0, 100, 0}), 0, 1e-12);
  // 13 mm from the nearest, beyond three spreads: none.
  EXPECT_FALSE(spread[3]);
  // Without the normals' gate (the base's motion): all three, 5, 5 and 2 mm away.
  const auto all = GaussianMean(pulls, 4).at({5, 0, 0});
  ASSERT_TRUE(all);
  const double near = std::exp(-25.0 / 32), nearest = std::exp(-4.0 / 32);
  const double total = 2 * near + nearest;
  EXPECT_NEAR(norm(*all - Vec3{4 * near / total, 100 * nearest / total, 0}), 0, 1e-12);
  EXPECT_FALSE(GaussianMean(pulls, 4).at({-13, 0, 0}));
}
