#include "imaging/heart_placement.h"
#include "imaging/median.h"
#include "imaging/slice_edges.h"
#include "io/errors.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// The images' smoothing for the placement's edges.
constexpr double edge_smoothing_mm = 1.5;

struct Section
{
  double height, area; // along the axis (mm), mm^2
};

/// r^2 of the least-squares fit of pi r^2 (1 - ((h - h0) / c)^2) to the
/// sections, and the RMS misfit.
std::pair<double, double> fit_radius(const std::vector<Section>& sections, double h0, double c)
{
  double sff = 0, sfa = 0;
  const auto profile = [&](double h) { return M_PI * std::max(0.0, 1 - std::pow((h - h0) / c, 2)); };
  for (const Section& s : sections)
    sff += profile(s.height) * profile(s.height), sfa += profile(s.height) * s.area;
  const double r2 = sfa / sff;
  double misfit = 0;
  for (const Section& s : sections)
    misfit += std::pow(r2 * profile(s.height) - s.area, 2);
  return {std::sqrt(r2), std::sqrt(misfit / sections.size())};
}
} // namespace

HeartPlacement place_heart(const CineExamination& exam, const BloodPools& pools, int phase,
                           const GenericCavity& generic, double edge_window_mm)
{
  const Vec3 n = exam.short_axis_normal;
  std::vector<Section> sections;
  Vec3 lv_sum{0, 0, 0}, rv_sum{0, 0, 0};
  double lv_weight = 0;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.short_axis[k].geometry;
    const SlicePools& p = pools.short_axis[k];
    const double lv = p.lv_area_mm2[phase], rv = p.rv_area_mm2[phase];
    if (lv == 0)
      continue;
    sections.push_back({dot(g.origin, n), lv});
    const Vec3 c_lv = pool_centroid(g, p.labels[phase], lv_pool);
    lv_sum = lv_sum + lv * c_lv;
    lv_weight += lv;
    if (rv > 0)
      rv_sum = rv_sum + rv * (pool_centroid(g, p.labels[phase], rv_pool) - c_lv);
  }
  if (sections.size() < 3)
    throw InputError(fmt::format("the LV blood pool is found on {} short-axis slices at phase "
                                 "{}; placing the heart needs three",
                                 sections.size(), phase));
  Vec3 rv_direction = rv_sum - dot(rv_sum, n) * n;
  if (norm(rv_direction) == 0)
    throw InputError("no RV blood pool found beside the LV: the heart cannot be oriented");
  rv_direction = normalised(rv_direction);

  // The apex and the base: the lowest and highest points of the LV pool on
  // the long-axis slices (their medians), the base kept between the most
  // basal short-axis slice with an LV pool and the next slice, which has
  // none (a long-axis pool may run on through the mitral valve). Heights
  // along the stack's normal.
  std::vector<double> low, high;
  for (const CineSlice& slice : exam.long_axis)
    if (const LongAxisPool pool = long_axis_lv_pool(slice, pools, phase); !pool.pixels.empty())
    {
      // Each end moved out to the blurred edge, as the wall's (see
      // lv_wall_thickness), along the axis as the slice shows it.
      const SliceEdges image(slice, phase, edge_smoothing_mm);
      const SliceGeometry& g = slice.geometry;
      const Vec3 up = normalised(n - dot(n, g.normal) * g.normal);
      const double half = edge_window_mm / 2;
      const double below = image.steepest(pool.lowest_point, -1.0 * up, half, half, false);
      const double above = image.steepest(pool.highest_point, up, half, half, false);
      low.push_back(dot(pool.lowest_point - below * up, n));
      high.push_back(dot(pool.highest_point + above * up, n));
    }
  if (low.empty())
    throw InputError("no long-axis slice crosses the LV blood pool: the apex cannot be placed");
  const auto [lowest, highest] = std::minmax_element(
      sections.begin(), sections.end(),
      [](const Section& a, const Section& b) { return a.height < b.height; });
  const double spacing = (highest->height - lowest->height) / (sections.size() - 1);
  // The LV narrows towards its apex.
  const bool apex_below = lowest->area < highest->area;
  const Vec3 axis = apex_below ? n : -1.0 * n;
  const double apex_h = apex_below ? median(low) : median(high);
  const double base_h
      = apex_below ? std::clamp(median(high), highest->height, highest->height + spacing)
                   : std::clamp(median(low), lowest->height - spacing, lowest->height);
  // The apex beyond every short-axis section of the LV pool (else the
  // fitted profile would miss them, and the length be the wrong way).
  const double apical_section = apex_below ? lowest->height : highest->height;
  if ((apex_below ? apical_section - apex_h : apex_h - apical_section) <= 0)
    throw InputError(fmt::format(
        "the long-axis slices put the LV's apex {:.1f} mm short of the most apical short-axis "
        "slice with an LV pool: the two stacks do not agree on where the apex is",
        std::abs(apical_section - apex_h)));
  const double length = std::abs(base_h - apex_h);
  const double s_long = length / (generic.base_z + generic.half_length);
  const double centre_h = apex_h + (apex_below ? 1 : -1) * generic.half_length * s_long;
  const auto [radius, rms] = fit_radius(sections, centre_h, generic.half_length * s_long);

  const Vec3 mean_lv = (1 / lv_weight) * lv_sum;
  HeartPlacement placement;
  placement.long_axis = axis;
  placement.centre = mean_lv + (centre_h - dot(mean_lv, n)) * n;
  placement.rv_direction = rv_direction;
  placement.radius = radius;
  placement.half_length = generic.half_length * s_long;
  placement.area_rms_mm2 = rms;

  const Vec3 ex = rv_direction, ez = axis, ey = cross(ez, ex);
  const double s_radial = radius / generic.radius;
  for (int i = 0; i < 3; ++i)
    placement.map.matrix[i] = {s_radial * ex[i], s_radial * ey[i], s_long * ez[i]};
  placement.map.offset = placement.centre;
  spdlog::info("placement: LV cavity {:.1f} mm long, radius {:.1f} mm (section areas fitted "
               "to {:.0f} mm^2 RMS); scales {:.3f} radial, {:.3f} long",
               length, radius, rms, s_radial, s_long);
  return placement;
}

HeartPlacement turned(const HeartPlacement& placement, double turn_deg)
{
  HeartPlacement t = placement;
  t.map = placement.map.after(turn_about_z(turn_deg));
  const double c = std::cos(turn_deg * M_PI / 180), s = std::sin(turn_deg * M_PI / 180);
  t.rv_direction = c * placement.rv_direction
                   + s * cross(placement.long_axis, placement.rv_direction);
  return t;
}

double lv_wall_thickness(const CineExamination& exam, const BloodPools& pools, int phase,
                         double edge_window_mm)
{
  constexpr double longest_mm = 25;
  const double dark = pools.mixture.dark_level();
  const double blood = pools.mixture.blood_threshold;
  std::vector<double> thickness;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.short_axis[k].geometry;
    const auto& labels = pools.short_axis[k].labels[phase];
    if (pools.short_axis[k].lv_area_mm2[phase] == 0)
      continue;
    const SliceEdges image(exam.short_axis[k], phase, edge_smoothing_mm);
    const Vec3 c = pool_centroid(g, labels, lv_pool);
    const double step = 0.5 * g.spacing[0];
    const auto label_at = [&](const Vec3& x)
    {
      const auto p = g.pixel(x);
      const long i = std::lround(p[0]), j = std::lround(p[1]);
      return i >= 0 && j >= 0 && i < g.size[0] && j < g.size[1] ? labels[i + j * g.size[0]]
                                                                 : std::uint8_t(no_pool);
    };
    for (int degree = 0; degree < 360; degree += 10)
    {
      const double a = degree * M_PI / 180;
      const Vec3 d = std::cos(a) * g.row + std::sin(a) * g.column;
      double r = 0;
      while (label_at(c + r * d) == lv_pool && r < 200)
        r += step;
      for (double w = 0; w <= longest_mm; w += step)
      {
        const auto value = image.intensity(c + (r + w) * d);
        if (!value)
          break;
        if (*value < dark || *value > blood)
        {
          // The pool ends where the blood class does, on the blood's side of
          // the blurred edge (a convex hull, never inside it); the dark
          // level lies half-way already.
          const double endo = image.steepest(c, d, r + edge_window_mm / 2, edge_window_mm / 2, false);
          if (w > 0 && r + w > endo)
            thickness.push_back(r + w - endo);
          break;
        }
      }
    }
  }
  if (thickness.empty())
    throw InputError("no LV wall found around the LV blood pools");
  return median(thickness);
}
} // namespace heart
