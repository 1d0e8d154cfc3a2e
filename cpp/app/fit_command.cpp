#include "app/commands.h"
#include "app/summary_json.h"
#include "fitting/annulus_tracking.h"
#include "fitting/breath_holds.h"
#include "fitting/placement_refinement.h"
#include "fitting/deformable_fit.h"
#include "fitting/guide_point_fit.h"
#include "fitting/motion_tracking.h"
#include "fitting/unloading.h"
#include "geometry/cavity_volumes.h"
#include "geometry/disc_volumes.h"
#include "geometry/ejection_fraction.h"
#include "geometry/fibres.h"
#include "geometry/generic_anatomy.h"
#include "geometry/mapped_heart.h"
#include "geometry/mesh_quality.h"
#include "geometry/surface_triangles.h"
#include "imaging/blood_pools.h"
#include "imaging/cine_examination.h"
#include "imaging/cine_timing.h"
#include "imaging/guide_points.h"
#include "imaging/heart_placement.h"
#include "imaging/nifti_reader.h"
#include "imaging/nifti_writer.h"
#include "imaging/overlay.h"
#include "imaging/rv_orientation.h"
#include "imaging/rv_width.h"
#include "io/errors.h"
#include "io/heart_model_file.h"
#include "io/on_rank_zero.h"
#include "io/result_directory.h"
#include "io/units.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <map>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// The end-diastolic phase: the first after the R wave, as cine series start.
constexpr int end_diastole = 0;

/// The triangles of the four scored surfaces, in heart_surfaces' order.
using SurfaceTriangles = std::array<std::vector<Triangle>, 4>;

/// Mean, median and 95th percentile of the distances (mm) from the points to
/// the surface.
nlohmann::json distance_json(const std::vector<Vec3>& points, const std::vector<int>& slices,
                             const std::vector<Triangle>& surface)
{
  std::vector<double> d;
  std::map<int, std::pair<double, int>> per_slice; // sum and number
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    d.push_back(distance_to_surface(points[i], surface));
    auto& [sum, count] = per_slice[slices[i]];
    sum += d.back(), ++count;
  }
  if (d.empty())
    return {{"points", 0}};
  nlohmann::json slices_json;
  for (const auto& [slice, sum_count] : per_slice)
    slices_json[std::to_string(slice)]
        = {{"points", sum_count.second}, {"mean", sum_count.first / sum_count.second}};
  std::sort(d.begin(), d.end());
  double mean = 0;
  for (double v : d)
    mean += v / d.size();
  // Linear between the order statistics (the median of an even count the
  // mean of the middle two).
  const auto quantile = [&d](double q)
  {
    const double at = q * (d.size() - 1);
    const std::size_t below = static_cast<std::size_t>(at);
    return below + 1 < d.size() ? d[below] + (at - below) * (d[below + 1] - d[below]) : d[below];
  };
  return {{"points", d.size()}, {"mean", mean},           {"median", quantile(0.5)},
          {"p95", quantile(0.95)}, {"per_slice", slices_json}};
}

/// The generic anatomy reshaped to the images: its LV wall as thick, once
/// placed with the LV cavity's `placed_radius`, as the images show it
/// (`wall_mm`; the apex in proportion), and its RV cavity `rv_width_mm`
/// wide when given (the semi-axis along its own y; the RV wall as thick as
/// the generic one) and tilted by `rv_tilt_deg` when given.
GenericAnatomy patient_anatomy(const Config& config, const GenericAnatomy& generic,
                               double wall_mm, double placed_radius,
                               std::optional<double> rv_width_mm,
                               std::optional<double> rv_tilt_deg = std::nullopt)
{
  const auto &endo = generic.lv_endo.semi_axes, &epi = generic.lv_epi.semi_axes;
  const double wall = wall_mm * endo[0] / placed_radius;
  Config shaped = config;
  shaped.set_text("geometry.epi_short_mm", fmt::format("{}", endo[0] + wall));
  shaped.set_text("geometry.epi_long_mm",
                  fmt::format("{}", endo[2] + (epi[2] - endo[2]) * wall / (epi[0] - endo[0])));
  if (rv_width_mm)
  {
    const double rv_wall = generic.rv_epi->semi_axes[1] - generic.rv_endo->semi_axes[1];
    shaped.set_text("geometry.rv_endo_tangential_mm", fmt::format("{}", *rv_width_mm));
    shaped.set_text("geometry.rv_epi_tangential_mm", fmt::format("{}", *rv_width_mm + rv_wall));
  }
  if (rv_tilt_deg)
    shaped.set_text("geometry.rv_tilt_deg", fmt::format("{}", *rv_tilt_deg));
  return GenericAnatomy::from_config(shaped);
}

/// The affine refinement of the placement (fit.affine_*) of `model`, not yet
/// mapped, to end-diastole; `record` gets what summary.json keeps.
AffineMap refined_placement(const Config& config, const HeartModel& model,
                            const HeartPlacement& placement, const CineExamination& exam,
                            nlohmann::json& record)
{
  const AffineRegistrationOptions options{static_cast<int>(config.integer("fit.affine_iterations")),
                                          config.real("fit.affine_smoothing_mm"),
                                          config.real("fit.affine_step_mm"),
                                          config.real("fit.affine_band_mm")};
  const PlacementRefinement refinement = refine_placement(
      model, placement, exam, end_diastole, options, config.real("fit.affine_voxel_mm"));
  const AffineRegistration& r = refinement.registration;
  record = {{"iterations", r.iterations},
            {"stop", r.stop},
            {"metric_before", r.metric_before},
            {"metric_after", r.metric_after},
            {"matrix", r.map.matrix},
            {"offset_mm", vector_json(r.map.offset)},
            {"determinant", r.map.determinant()},
            {"applied", refinement.warning.empty()}};
  if (!refinement.warning.empty())
    record["warning"] = refinement.warning;
  return refinement.map;
}

/// The geometry of every slice, short axis then long axis.
std::vector<SliceGeometry> slice_geometries(const CineExamination& exam)
{
  std::vector<SliceGeometry> g;
  for (const auto* slices : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& s : *slices)
      g.push_back(s.geometry);
  return g;
}

/// The distances from each surface's reference points to its triangles.
nlohmann::json surface_distances(const GuidePoints& points,
                                 const SurfaceTriangles& surfaces)
{
  nlohmann::json distances;
  for (HeartSurface s : heart_surfaces)
    distances[name(s)] = distance_json(points.surface[static_cast<int>(s)],
                                       points.slice[static_cast<int>(s)],
                                       surfaces[static_cast<int>(s)]);
  return distances;
}

/// The short-axis slices' planes, in order along the stack.
std::vector<Plane> short_axis_planes(const CineExamination& exam)
{
  std::vector<Plane> planes;
  for (const CineSlice& s : exam.short_axis)
    planes.push_back({s.geometry.origin, s.geometry.normal});
  return planes;
}

/// The volumes (ml) of every phase, the mesh's and the cavities' by disc
/// summation on the short-axis slices (`surfaces` per phase), and the
/// ejection fractions from each when there are several phases.
void add_volumes(nlohmann::json& summary, const std::vector<double>& t_ms,
                 const std::vector<Volumes>& volumes, const std::vector<SurfaceTriangles>& surfaces,
                 const CineExamination& exam)
{
  nlohmann::json per_phase = {{"t_ms", t_ms}}, discs = {{"t_ms", t_ms}};
  std::map<std::string, std::vector<double>> ml, disc_ml;
  for (const auto& [key, member] : {std::pair{"lv_cavity", &Volumes::lv_cavity},
                                    std::pair{"rv_cavity", &Volumes::rv_cavity},
                                    std::pair{"myocardium", &Volumes::myocardium}})
  {
    for (const Volumes& phase : volumes)
      ml[key].push_back(phase.*member / units::ml);
    per_phase[key] = ml[key];
  }
  const std::vector<Plane> planes = short_axis_planes(exam);
  for (const auto& [key, surface] : {std::pair{"lv_cavity", HeartSurface::lv_endocardium},
                                     std::pair{"rv_cavity", HeartSurface::rv_endocardium}})
  {
    for (const SurfaceTriangles& phase : surfaces)
      disc_ml[key].push_back(disc_volume(phase[static_cast<int>(surface)], planes) * units::mm3
                               / units::ml);
    discs[key] = disc_ml[key];
  }
  summary["volumes_ml"] = per_phase;
  summary["disc_volumes_ml"] = discs;
  if (volumes.size() < 2)
    return;
  const double lv = EjectionFraction::of(ml["lv_cavity"]).percent(),
               rv = EjectionFraction::of(ml["rv_cavity"]).percent();
  const double lv_discs = EjectionFraction::of(disc_ml["lv_cavity"]).percent(),
               rv_discs = EjectionFraction::of(disc_ml["rv_cavity"]).percent();
  summary["ef_percent"] = {{"lv", lv}, {"rv", rv}};
  summary["ef_percent_discs"] = {{"lv", lv_discs}, {"rv", rv_discs}};
  spdlog::info("from the tracked volumes: LV EF {:.1f} %, RV EF {:.1f} %; by disc summation on "
               "the short-axis slices {:.1f} % and {:.1f} %",
               lv, rv, lv_discs, rv_discs);
}

/// The blood pools of every phase as label images (NIfTI, one per slice):
/// PoolLabel on the short-axis slices, the LV (1) on the long-axis ones.
void write_pool_labels(const CineExamination& exam, const BloodPools& pools,
                       const std::filesystem::path& folder)
{
  std::filesystem::create_directories(folder);
  const auto write = [&](const CineSlice& slice, const auto& labels_of, const std::string& name)
  {
    CineSlice labels{slice.source, slice.description, slice.geometry, slice.trigger_ms, {}};
    for (int phase = 0; phase < slice.phases(); ++phase)
      labels.frames.push_back(labels_of(phase));
    write_nifti_stack({&labels}, slice.geometry.thickness, folder / name);
  };
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    write(
        exam.short_axis[k],
        [&](int phase)
        {
          const auto& l = pools.short_axis[k].labels[phase];
          return std::vector<float>(l.begin(), l.end());
        },
        fmt::format("sax_{:02d}.nii.gz", k + 1));
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
    write(
        exam.long_axis[k],
        [&](int phase)
        {
          const auto l = long_axis_pools(exam, exam.long_axis[k], pools, phase);
          return std::vector<float>(l.begin(), l.end());
        },
        fmt::format("lax_{:02d}.nii.gz", k + 1));
}

/// The fitted surfaces' sections on every slice at `phase`, named by
/// `label` ("ed", "es"), with the analyst's points of that phase if given
/// (rank 0).
void write_overlays(const CineExamination& exam, int phase, const std::string& label,
                    const SurfaceTriangles& surfaces,
                    const std::optional<GuidePoints>& reference, ResultDirectory& results)
{
  constexpr std::array<std::array<unsigned char, 3>, 4> colours
      = {{{255, 40, 40}, {255, 220, 0}, {40, 120, 255}, {0, 230, 230}}};
  const auto draw = [&](const CineSlice& slice, const std::string& name)
  {
    const SliceGeometry& g = slice.geometry;
    std::vector<OverlayCurve> curves;
    for (int s = 0; s < 4; ++s)
      curves.push_back({plane_section(surfaces[s], g.origin, g.normal), colours[s]});
    if (reference)
    {
      // The analyst's points on this slice, as small green crosses.
      OverlayCurve points{{}, {0, 255, 0}};
      for (const auto& surface : reference->surface)
        for (const Vec3& x : surface)
          if (g.holds(x))
          {
            const Vec3 a = 0.7 * g.spacing[0] * g.row, b = 0.7 * g.spacing[1] * g.column;
            points.segments.push_back({x - a, x + a});
            points.segments.push_back({x - b, x + b});
          }
      curves.push_back(points);
    }
    write_overlay_png(slice, phase, curves, results.file("overlay_" + name));
  };
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    draw(exam.short_axis[k], fmt::format("sax{}_{}.png", k + 1, label));
  for (std::size_t k = 0; k < exam.long_axis.size(); ++k)
    draw(exam.long_axis[k], fmt::format("lax{}_{}.png", k + 1, label));
}

/// The surfaces the tracking observes (fit.observed_surfaces).
std::vector<HeartSurface> observed_surfaces(const Config& config)
{
  if (config.string("fit.observed_surfaces") == "lv")
    return {HeartSurface::lv_endocardium, HeartSurface::lv_epicardium};
  return {heart_surfaces.begin(), heart_surfaces.end()};
}

/// Writes mesh.xdmf, the beat's reference: the fitted heart, or, with
/// `unloaded`, the heart whose preload by the beat of `patient` is the fitted
/// one (reported in `summary`). The model is left as fitted; returns the
/// reference's node coordinates. Collective.
std::vector<double> write_reference_mesh(HeartModel& model, const Config& patient, bool unloaded,
                                         ResultDirectory& results, nlohmann::json& summary)
{
  const auto x = model.mesh->geometry().x();
  const std::vector<double> fitted_nodes(x.begin(), x.end());
  const HeartModel fitted = model;
  if (unloaded)
  {
    spdlog::info("unloading the fitted heart from the atrial pressures");
    const std::vector<double> fitted_volumes = signed_cell_volumes(*model.mesh);
    const Unloading unloading = unload(model, patient);
    if (const std::int64_t inverted = inverted_cells(*model.mesh, fitted_volumes); inverted > 0)
      throw ComputationError(fmt::format("the unloading turned {} elements inside out; "
                                         "fit.unload_iterations = 0 keeps the fitted heart as the "
                                         "beat's reference",
                                         inverted));
    const Volumes v = measure_volumes(model);
    const QualityStatistics quality = mesh_quality(*model.mesh);
    spdlog::info("unloaded heart (mesh.xdmf): quality mean {:.3f} min {:.3f}", quality.mean,
                 quality.min);
    summary["unloading"] = {{"misfit_mm", unloading.misfit_mm},
                            {"relaxation", unloading.relaxation},
                            {"quality", quality_json(quality)},
                            {"volumes_ml", volumes_json(v)}};
  }
  const std::vector<double> reference(x.begin(), x.end());
  {
    dolfinx::io::XDMFFile file(model.mesh->comm(), results.file("mesh.xdmf", {"mesh.h5"}), "w");
    write_heart_model(file, model);
  }
  std::ranges::copy(fitted_nodes, x.begin());
  model = fitted;
  return reference;
}

/// The configuration of a beat and an estimation on the fitted heart: the
/// fit's own, with the cine's cycle as the beat's time grid (observations at
/// every phase), the Robin base (the fitted base is not normal to z) held in
/// its plane, displacements observed from end-diastole and along the
/// surface's normal, as the tracking measures them, and, unless groups are
/// configured, one sigma_0 per AHA segment.
Config patient_config(Config config, const CineTiming& timing)
{
  // The cavity pressures' resultant on the fitted base's openings has a part
  // in the base plane (the generic's is a plane of symmetry): springs 100
  // times the generic's hold the heart (its surface nodes move by 5 mm on
  // average at systole, the wall's shortening included), where those let it
  // swing by 25 cm.
  config.set_text("boundary.base_spring_kpa_per_mm",
                  fmt::format("{}", 100 * config.real("boundary.base_spring_kpa_per_mm")));
  config.set_text("time.dt_ms", fmt::format("{}", timing.dt_ms));
  config.set_text("time.period_ms", fmt::format("{}", timing.period_ms));
  config.set_text("time.beats", "1");
  config.set_text("observation.every_ms", fmt::format("{}", timing.frame_ms));
  config.set_text("observation.origin", "\"end-diastole\"");
  config.set_text("observation.components", "\"normal\"");
  config.set_text("boundary.base", "\"robin\"");
  config.set_text("mechanics.formulation",
                  fmt::format("\"{}\"", config.string("fit.formulation")));
  if (config.lists("estimation.groups").empty())
    config.set_text("estimation.groups", "[[1], [2], [3], [4], [5], [6], [7], [8], [9], [10], "
                                         "[11], [12], [13], [14], [15], [16], [17]]");
  return config;
}

/// The triangles of the four scored surfaces, as the model has them now.
SurfaceTriangles scored_surfaces(const HeartModel& model)
{
  SurfaceTriangles surfaces;
  for (HeartSurface s : heart_surfaces)
    surfaces[static_cast<int>(s)] = scored_triangles(model, s);
  return surfaces;
}

/// The generic anatomy shaped to the images and its placement.
struct ShapedAnatomy
{
  GenericAnatomy anatomy;
  HeartPlacement placement;
  double lv_wall_mm;
  nlohmann::json rv; ///< the RV's fit to its pools, as summary.json keeps it
};

/// Places the generic heart by the end-diastolic pools, with its LV wall as
/// thick as the images show it and, as configured, its RV's width
/// (fit.rv_width_from_pools) or width, turn and tilt
/// (fit.rv_orientation_from_pools) fitted to the RV pools.
ShapedAnatomy shape_to_images(const Config& config, const GenericAnatomy& generic,
                              const CineExamination& exam, const BloodPools& pools,
                              double edge_window_mm)
{
  const HeartPlacement placement = place_heart(
      exam, pools, end_diastole,
      {generic.lv_endo.semi_axes[0], generic.lv_endo.semi_axes[2], generic.base_z},
      edge_window_mm);
  const double wall_mm = lv_wall_thickness(exam, pools, end_diastole, edge_window_mm);
  spdlog::info("LV wall {:.1f} mm thick in the images", wall_mm);
  const GenericAnatomy walled
      = patient_anatomy(config, generic, wall_mm, placement.radius, std::nullopt);
  if (config.boolean("fit.rv_orientation_from_pools"))
  {
    const RvOrientationFit rv = fit_rv_orientation(exam, pools, end_diastole, placement.map,
                                                   *walled.rv_endo, walled.lv_epi);
    return {patient_anatomy(config, generic, wall_mm, placement.radius, rv.tangential_mm,
                            rv.tilt_deg),
            turned(placement, rv.turn_deg),
            wall_mm,
            {{"fitted", true},
             {"tangential_mm", rv.tangential_mm},
             {"turn_deg", rv.turn_deg},
             {"tilt_deg", rv.tilt_deg},
             {"at_bound", rv.width_at_bound || rv.turn_at_bound || rv.tilt_at_bound},
             {"misfit_mm", {{"generic", rv.misfit_generic_mm}, {"fitted", rv.misfit_mm}}}}};
  }
  if (config.boolean("fit.rv_width_from_pools"))
  {
    const RvWidthFit rv = fit_rv_width(exam, pools, end_diastole, placement.map,
                                       *walled.rv_endo, walled.lv_epi);
    return {patient_anatomy(config, generic, wall_mm, placement.radius, rv.tangential_mm),
            placement,
            wall_mm,
            {{"fitted", true},
             {"tangential_mm", rv.tangential_mm},
             {"at_bound", rv.at_bound},
             {"misfit_mm2", {{"generic", rv.misfit_generic_mm2}, {"fitted", rv.misfit_mm2}}}}};
  }
  return {walled, placement, wall_mm, {{"fitted", false}}};
}

/// The deformable model's fit of end-diastole from the placed heart: to the
/// analyst's points with fit.forces = "guide-points" (as they were drawn, on
/// the slices as acquired), else to the images' edges, with
/// fit.shift_rounds rounds of breath-hold corrections of `exam`'s slices,
/// each followed by a fresh fit from the placement (the model bends part of
/// the way towards a shifted slice, and only a fresh fit drops that part).
/// Then the fitted mesh's base plane and fibres, as it has them when read
/// from its file for a beat. Returns what summary.json keeps.
nlohmann::json fit_end_diastole(const Config& config, const DeformableFitOptions& options,
                                DeformableFit& deform, HeartModel& model, CineExamination& exam,
                                const BloodPools& pools,
                                const std::optional<GuidePoints>& guide_points)
{
  const bool guided = config.string("fit.forces") == "guide-points";
  spdlog::info("deformable model: {} iterations towards the {} of phase {}", options.iterations,
               guided ? "analyst's points" : "edges", end_diastole);
  nlohmann::json record;
  if (guided)
  {
    const auto [before, after]
        = fit_to_guide_points(deform, model, exam, end_diastole, *guide_points, options);
    record["guide_point_distance_mm"] = {before, after};
  }
  else
  {
    const auto x = model.mesh->geometry().x();
    const std::vector<double> placed_nodes(x.begin(), x.end());
    std::vector<FitIteration> progress
        = deform.fit(exam, pools, end_diastole, options.iterations);
    std::vector<SliceShift> shifts;
    for (int round = 0; round < config.integer("fit.shift_rounds"); ++round)
    {
      correct_slice_shifts(deform, exam, pools, end_diastole, shifts);
      deform.restart_from(placed_nodes, deform.stiffness_kpa());
      progress = deform.fit(exam, pools, end_diastole, options.iterations);
    }
    record["slice_shifts_mm"] = nlohmann::json::array();
    for (const SliceShift& s : shifts)
      record["slice_shifts_mm"].push_back(
          {{"slice", s.slice}, {"found", s.found}, {"shift", vector_json(s.shift)}});
    record["nodes_on_edges"] = {progress.front().nodes_on_edges, progress.back().nodes_on_edges};
    record["edge_distance_mm"]
        = {progress.front().mean_edge_distance_mm, progress.back().mean_edge_distance_mm};
  }
  find_base_plane(model);
  compute_fibres_by_segment(model, config.real("fibres.endo_deg"), config.real("fibres.epi_deg"));
  return record;
}

/// The mean height (mm) of the `base` nodes on `long_axis`. Collective.
double base_height(const HeartModel& model, const std::vector<std::int32_t>& base,
                   const Vec3& long_axis)
{
  const auto x = model.mesh->geometry().x();
  double sums[2] = {0, double(base.size())};
  for (std::int32_t n : base)
    sums[0] += dot(Vec3{x[3 * n], x[3 * n + 1], x[3 * n + 2]}, long_axis);
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, model.mesh->comm());
  return sums[0] / sums[1] / units::mm;
}

/// The tracked phases' volumes and scored surfaces.
struct TrackedPhases
{
  std::vector<Volumes> volumes;
  std::vector<SurfaceTriangles> surfaces;
};

/// Every later phase followed from the one before (fit.track_*), from the
/// fitted end-diastole: to its analyst's points with fit.forces =
/// "guide-points", else to the images' edges with the base's points
/// followed (fit.annulus_patch_mm). Writes motion.xdmf, observations.csv
/// (displacements from `reference_nodes`, the beat's reference) and
/// volumes.csv; `summary` gets the base's descent, the tracking's
/// stiffening and the annulus's points. Collective.
TrackedPhases track_phases(const Config& config, const DeformableFitOptions& options,
                           DeformableFit& deform, HeartModel& model, const CineExamination& exam,
                           const BloodPools& pools, const CineTiming& timing, const Vec3& long_axis,
                           const std::optional<std::filesystem::path>& reference_folder,
                           const std::vector<double>& reference_nodes, ResultDirectory& results,
                           nlohmann::json& summary)
{
  spdlog::info("tracking {} phases, {} iterations each", exam.phases() - 1,
               options.track_iterations);
  const bool guided = config.string("fit.forces") == "guide-points";
  dolfinx::io::XDMFFile motion(model.mesh->comm(), results.file("motion.xdmf", {"motion.h5"}),
                               "w");
  write_heart_model(motion, model);
  TrackedPhases tracked;
  const std::vector<std::int32_t> base = base_nodes(model);
  const double base_first = base_height(model, base, long_axis);
  std::vector<double> base_descent;
  std::optional<AnnulusTracking> annulus;
  if (config.real("fit.annulus_patch_mm") > 0 and !guided)
    annulus.emplace(model, exam, AnnulusTrackingOptions::from_config(config));
  const auto keep_surfaces = [&](int phase)
  {
    tracked.surfaces.push_back(scored_surfaces(model));
    base_descent.push_back(base_first - base_height(model, base, long_axis));
    if (annulus)
      spdlog::info("  {} base points followed", annulus->followed(phase));
  };
  // A phase's targets: its analyst's points, pulling the surfaces where
  // they are at every stage, or the base's points followed.
  const auto prepare = [&](int phase)
  {
    if (guided)
    {
      const GuidePoints points = read_guide_points(*reference_folder, phase);
      deform.set_stage_targets([&model, points, k = options.edge_force_kpa_per_mm]
                               { return guide_point_targets(model, points, k).targets; });
    }
    else if (annulus)
      deform.set_point_targets(annulus->advance(model, phase));
  };
  deform.set_elasticity(options.track_stiffness_kpa, options.track_poisson);
  const TrackedMotion motion_tracked
      = track_motion(deform, model, exam, pools, options.track_iterations, timing.phase_ms,
                     observed_surfaces(config), reference_nodes, motion, prepare, keep_surfaces);
  summary["base_descent_mm"] = base_descent;
  summary["tracking_stiffening"] = motion_tracked.stiffening;
  if (annulus)
  {
    std::vector<std::size_t> followed;
    for (int phase = 0; phase < exam.phases(); ++phase)
      followed.push_back(annulus->followed(phase));
    summary["annulus_points"] = followed;
  }
  motion.close();
  results.write_paraview_view("motion.xdmf", "motion_paraview.xdmf");
  results.write_text("observations.csv", motion_tracked.observations.displacement_csv());
  results.write_text("volumes.csv", motion_tracked.observations.volume_csv());
  tracked.volumes = motion_tracked.volumes;
  return tracked;
}

/// The phase of the smallest LV cavity.
int smallest_lv_cavity(const std::vector<Volumes>& volumes)
{
  return static_cast<int>(std::ranges::min_element(volumes, {}, &Volumes::lv_cavity)
                          - volumes.begin());
}
/// An InputError naming the contour files of `folder` that the phases after
/// end-diastole lack.
void check_contours_of_every_phase(const std::filesystem::path& folder, int phases)
{
  std::vector<std::string> missing;
  for (int phase = 1; phase < phases; ++phase)
    if (const auto file = guide_point_file(folder, phase); !std::filesystem::exists(file))
      missing.push_back(file.filename().string());
  if (!missing.empty())
    throw InputError(fmt::format("fit.forces = \"guide-points\" tracks every phase to its "
                                 "contour points, and '{}' lacks {} (or set "
                                 "fit.track_iterations = 0)",
                                 folder.string(), fmt::join(missing, ", ")));
}

/// The scored surfaces of `model`, not yet mapped, carried by `map`.
SurfaceTriangles mapped_surfaces(const HeartModel& model, const AffineMap& map)
{
  SurfaceTriangles surfaces = scored_surfaces(model);
  for (std::vector<Triangle>& surface : surfaces)
    for (Triangle& t : surface)
      for (Vec3& x : t)
        x = map(x);
  return surfaces;
}

/// summary.json's account of the images: their numbers, the intensity
/// classes and the end-diastolic pools of the short-axis slices.
nlohmann::json images_json(const CineExamination& exam, const BloodPools& pools)
{
  nlohmann::json slices = nlohmann::json::array();
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    slices.push_back({{"source", exam.short_axis[k].source},
                      {"lv_pool_mm2", pools.short_axis[k].lv_area_mm2[end_diastole]},
                      {"rv_pool_mm2", pools.short_axis[k].rv_area_mm2[end_diastole]}});
  const IntensityMixture& m = pools.mixture;
  return {{"images",
           {{"short_axis", exam.short_axis.size()},
            {"long_axis", exam.long_axis.size()},
            {"phases", exam.phases()},
            {"end_diastole_phase", end_diastole}}},
          {"intensity_classes",
           {{"mean", m.mean}, {"sd", m.sd}, {"weight", m.weight}, {"blood_threshold", m.blood_threshold}}},
          {"short_axis_pools_ed", slices}};
}

/// summary.json's `transform`: the placement, the anatomy's shaping and the
/// affine refinement's record.
nlohmann::json transform_json(const ShapedAnatomy& shaped, const nlohmann::json& affine)
{
  const HeartPlacement& placement = shaped.placement;
  return {{"matrix", placement.map.matrix},
          {"offset_mm", vector_json(placement.map.offset)},
          {"long_axis", vector_json(placement.long_axis)},
          {"rv_direction", vector_json(placement.rv_direction)},
          {"lv_cavity_radius_mm", placement.radius},
          {"lv_cavity_half_length_mm", placement.half_length},
          {"section_area_rms_mm2", placement.area_rms_mm2},
          {"lv_wall_mm", shaped.lv_wall_mm},
          {"rv_width", shaped.rv},
          {"affine_refinement", affine}};
}

/// summary.json's `beat`: the cine's time grid for the beat.
nlohmann::json beat_json(const CineTiming& timing)
{
  return {{"cycle_ms", timing.cycle_ms},
          {"period_ms", timing.period_ms},
          {"frame_ms", timing.frame_ms},
          {"dt_ms", timing.dt_ms},
          {"steps_per_frame", timing.steps_per_frame},
          {"off_grid_ms", timing.off_grid_ms}};
}

/// The end-diastolic surfaces of the placement, of the affine refinement and
/// of the deformable model.
struct FitStages
{
  const SurfaceTriangles *placement, *affine, *fitted;
};

/// The analyst's end-diastolic points' distances to the surfaces of each
/// stage (`fitted_points`: where the breath-hold corrections move them, for
/// the fitted ones) into `summary`, and on the terminal.
void add_distances(nlohmann::json& summary, const GuidePoints& points,
                   const GuidePoints& fitted_points, const FitStages& stages)
{
  const nlohmann::json distances = surface_distances(fitted_points, *stages.fitted),
                       placement_distances = surface_distances(points, *stages.placement),
                       affine_distances = surface_distances(points, *stages.affine);
  for (HeartSurface s : heart_surfaces)
    if (const nlohmann::json& d = distances[name(s)]; d.contains("mean"))
      spdlog::info("{}: {:.2f} mm mean, {:.2f} median, {:.2f} p95 from {} reference points "
                   "({:.2f} mm mean after the placement, {:.2f} after the affine refinement)",
                   name(s), d["mean"].get<double>(), d["median"].get<double>(),
                   d["p95"].get<double>(), d["points"].get<std::size_t>(),
                   placement_distances[name(s)]["mean"].get<double>(),
                   affine_distances[name(s)]["mean"].get<double>());
  summary["distance_mm"] = distances;
  summary["placement_distance_mm"] = placement_distances;
  summary["affine_distance_mm"] = affine_distances;
}
} // namespace

void run_fit(const Config& config, const std::optional<std::filesystem::path>& dicom,
             const std::vector<std::filesystem::path>& nifti,
             const std::optional<std::filesystem::path>& reference_folder,
             const std::filesystem::path& out, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const GenericAnatomy generic = GenericAnatomy::from_config(config);
  if (!generic.biventricular())
    throw InputError("heart fit needs the bi-ventricular anatomy (geometry.kind = \"biv\")");
  if (config.string("fit.forces") == "guide-points" and !reference_folder)
    throw InputError("fit.forces = \"guide-points\" pulls the model to an analyst's contour "
                     "points: give their folder with --reference");
  const std::optional<GuidePoints> guide_points
      = reference_folder ? std::optional(read_guide_points(*reference_folder, end_diastole))
                         : std::nullopt;
  ResultDirectory results(comm, out);

  CineExamination exam = dicom ? read_cine_dicom(*dicom) : read_cine_nifti(nifti);
  const DeformableFitOptions options = DeformableFitOptions::from_config(config);
  // Tracked to the analyst's points, every phase needs its file: known now,
  // not after the fit of end-diastole.
  if (guide_points and config.string("fit.forces") == "guide-points"
      and options.iterations > 0 and options.track_iterations > 0)
    check_contours_of_every_phase(*reference_folder, exam.phases());
  const CineTiming timing = cine_timing(exam, config.real("time.dt_ms"));
  // A phase's time is a mean over slices whose own TriggerTimes differ far
  // more than a tenth of a step: moving it that much onto the grid is nothing.
  if (timing.off_grid_ms > 0.1 * timing.dt_ms)
    spdlog::warn("the phases are not evenly spaced: one is moved by {:.3g} ms onto the beat's "
                 "time steps of {:.4g} ms",
                 timing.off_grid_ms, timing.dt_ms);
  const BloodPools pools = segment_blood_pools(exam);
  const std::filesystem::path pool_labels = results.file("pools");
  on_rank_zero(comm, [&] { write_pool_labels(exam, pools, pool_labels); });
  const ShapedAnatomy shaped
      = shape_to_images(config, generic, exam, pools, options.edge_window_mm);
  const HeartPlacement& placement = shaped.placement;

  spdlog::info("meshing the generic heart (target edge {} mm)", config.real("mesh.size_mm"));
  HeartModel model = build_heart_model(comm, shaped.anatomy, config.real("mesh.size_mm"),
                                       config.real("fibres.endo_deg"), config.real("fibres.epi_deg"));
  model.mesh->topology_mutable().create_connectivity(2, 3);
  const QualityStatistics before = mesh_quality(*model.mesh);
  // The placement's surfaces, as they are scored, before any refinement.
  const SurfaceTriangles placement_surfaces = mapped_surfaces(model, placement.map);
  nlohmann::json affine = {{"iterations", 0}, {"applied", false}};
  const AffineMap map = config.integer("fit.affine_iterations") > 0
                            ? refined_placement(config, model, placement, exam, affine)
                            : placement.map;
  map_heart_model(model, map, config.real("fibres.endo_deg"), config.real("fibres.epi_deg"));
  const SurfaceTriangles refined = scored_surfaces(model);

  // The analyst's points are scored where the slices' breath-hold
  // corrections move them, as the fitted heart is.
  const std::vector<SliceGeometry> acquired = slice_geometries(exam);
  const auto on_corrected_slices = [&](const std::optional<GuidePoints>& points)
  {
    return points ? std::optional(moved_with_slices(*points, acquired, slice_geometries(exam)))
                  : std::nullopt;
  };
  nlohmann::json deformable
      = {{"iterations", options.iterations}, {"forces", config.string("fit.forces")}};
  std::optional<DeformableFit> deform;
  if (options.iterations > 0)
  {
    deform.emplace(model, options);
    deformable.update(fit_end_diastole(config, options, *deform, model, exam, pools, guide_points));
  }
  const QualityStatistics after = mesh_quality(*model.mesh);
  const Volumes v = measure_volumes(model);
  const SurfaceTriangles surfaces = scored_surfaces(model);
  const std::optional<GuidePoints> guide_points_fitted = on_corrected_slices(guide_points);

  using units::ml;
  nlohmann::json summary = images_json(exam, pools);
  summary.update({{"stage", options.iterations > 0 ? "deformable" : "placement"},
                  {"deformable", deformable},
                  {"transform", transform_json(shaped, affine)},
                  {"beat", beat_json(timing)},
                  {"nodes", model.mesh->geometry().index_map()->size_global()},
                  {"quality", {{"before", quality_json(before)}, {"after", quality_json(after)}}}});
  spdlog::info("fitted heart: LV cavity {:.1f} ml, RV cavity {:.1f} ml, myocardium {:.1f} ml; "
               "quality mean {:.3f} min {:.3f}",
               v.lv_cavity / ml, v.rv_cavity / ml, v.myocardium / ml, after.mean, after.min);
  if (guide_points)
    add_distances(summary, *guide_points, *guide_points_fitted,
                  {&placement_surfaces, &refined, &surfaces});

  const Config patient = patient_config(config, timing);
  const std::vector<double> reference_nodes = write_reference_mesh(
      model, patient, deform && config.integer("fit.unload_iterations") > 0, results, summary);
  results.write_paraview_view("mesh.xdmf", "mesh_paraview.xdmf", "boundary_paraview.xdmf");
  results.write_text("patient.toml",
                     "# A beat and an estimation on the fitted heart (`heart fit`): the fit's\n"
                     "# configuration, with its time grid from the cine's cycle, the Robin\n"
                     "# base held in its plane and observations from end-diastole.\n\n"
                         + patient.to_toml(true));

  // The volumes of every phase, by tracking when there is a deformable model.
  std::vector<double> t_ms = {0};
  std::vector<Volumes> volumes = {v};
  std::vector<SurfaceTriangles> phase_surfaces = {surfaces};
  if (deform && options.track_iterations > 0)
  {
    const TrackedPhases tracked
        = track_phases(config, options, *deform, model, exam, pools, timing, placement.long_axis,
                       reference_folder, reference_nodes, results, summary);
    t_ms = timing.phase_ms;
    volumes = tracked.volumes;
    phase_surfaces = tracked.surfaces;
    // End-systole: the analyst's (the smallest LV contours), or else the
    // smallest tracked LV cavity.
    const std::optional<int> analysts
        = reference_folder ? end_systolic_frame(*reference_folder, exam.phases()) : std::nullopt;
    const int es = analysts ? *analysts : smallest_lv_cavity(volumes);
    const std::optional<GuidePoints> es_points = on_corrected_slices(
        analysts ? std::optional(read_guide_points(*reference_folder, es)) : std::nullopt);
    summary["end_systole_phase"] = es;
    if (es_points)
    {
      summary["distance_mm_es"] = surface_distances(*es_points, tracked.surfaces[es]);
      summary["distance_mm_es"]["phase"] = es;
    }
    on_rank_zero(comm, [&]
                 { write_overlays(exam, es, "es", tracked.surfaces[es], es_points, results); });
  }
  add_volumes(summary, t_ms, volumes, phase_surfaces, exam);
  on_rank_zero(comm,
               [&]
               { write_overlays(exam, end_diastole, "ed", surfaces, guide_points_fitted, results); });
  results.commit(summary, start);
}
} // namespace heart
