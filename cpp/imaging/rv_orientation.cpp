#include "imaging/rv_orientation.h"
#include "io/errors.h"

#include <algorithm>
#include <cmath>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
/// The distance from x to the surface of e, to first order: |rho - 1| /
/// |grad rho|, with the point there, x - (rho - 1) grad rho / |grad rho|^2.
struct SurfaceDistance
{
  double distance;
  Vec3 nearest;
};

SurfaceDistance surface_distance(const Ellipsoid& e, const Vec3& x)
{
  const Vec3 b = e.body(x);
  Vec3 g_body; // grad rho in the body frame, times rho
  double rho2 = 0;
  for (int i = 0; i < 3; ++i)
  {
    rho2 += std::pow(b[i] / e.semi_axes[i], 2);
    g_body[i] = b[i] / (e.semi_axes[i] * e.semi_axes[i]);
  }
  const double rho = std::sqrt(rho2), g = norm(g_body) / rho, step = (rho - 1) / (g * g * rho);
  return {std::abs(rho - 1) / g, x - step * e.from_body(g_body)};
}

/// The distance from x to the RV cavity's boundary: the RV endocardium
/// outside the LV epicardium (the free wall) and the LV epicardium inside
/// the RV endocardium (the septum). Where neither surface's nearest point
/// lies on the boundary, x is nearest the junction of the two, at least
/// the farther of the two distances away.
double cavity_distance(const Ellipsoid& rv_endo, const Ellipsoid& lv_epi, const Vec3& x)
{
  const SurfaceDistance rv = surface_distance(rv_endo, x), lv = surface_distance(lv_epi, x);
  const bool rv_on = lv_epi.rho(rv.nearest) >= 1, lv_on = rv_endo.rho(lv.nearest) <= 1;
  if (rv_on && lv_on)
    return std::min(rv.distance, lv.distance);
  if (rv_on || lv_on)
    return rv_on ? rv.distance : lv.distance;
  return std::max(rv.distance, lv.distance);
}

/// The points where a heart turned by turn_deg about the generic z sees
/// them: turned back by -turn_deg.
std::vector<Vec3> turned_back(const std::vector<Vec3>& points, double turn_deg)
{
  const AffineMap back = turn_about_z(-turn_deg);
  std::vector<Vec3> turned;
  turned.reserve(points.size());
  for (const Vec3& x : points)
    turned.push_back(back(x));
  return turned;
}

/// The RV pools of one phase on the short-axis slices that cut the LV cavity, as
/// the fit compares them with the model: the pools' edge, midway between a
/// pool's pixel and each 4-neighbour outside it (generic mm).
std::vector<Vec3> rv_pool_edge(const CineExamination& exam, const BloodPools& pools, int phase,
                 const AffineMap& placement)
{
  std::vector<Vec3> edge;
  const AffineMap to_generic = placement.inverse();
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
    if (cuts_lv_cavity(pools, k, phase))
      for (const Vec3& p : pool_edge(exam.short_axis[k].geometry, pools.short_axis[k].labels[phase], rv_pool))
        edge.push_back(to_generic(p));
  return edge;
}

/// The mean distance from the pools' edge (as the turned heart sees it) to
/// the boundary of the RV cavity of `shape`.
double misfit(const std::vector<Vec3>& edge, const Ellipsoid& shape, const Ellipsoid& lv_epi)
{
  double sum = 0;
  for (const Vec3& x : edge)
    sum += cavity_distance(shape, lv_epi, x);
  return sum / edge.size();
}
} // namespace

RvOrientationFit fit_rv_orientation(const CineExamination& exam, const BloodPools& pools,
                                    int phase, const AffineMap& placement,
                                    const Ellipsoid& rv_endo, const Ellipsoid& lv_epi)
{
  const std::vector<Vec3> edge = rv_pool_edge(exam, pools, phase, placement);
  if (edge.empty())
    throw ComputationError("the RV's orientation: no RV pool on the short-axis slices that cut "
                           "the LV cavity at end-diastole (check pools/, or set fit.rv_orientation_from_pools = "
                           "false)");
  const double b0 = rv_endo.semi_axes[1], lowest = 0.5 * b0, highest = 1.5 * b0;
  const auto misfit_of = [&](const std::vector<Vec3>& points, double tilt, double width)
  {
    Ellipsoid shape = rv_endo;
    shape.tilt_deg = tilt, shape.semi_axes[1] = width;
    return misfit(points, shape, lv_epi);
  };
  const double generic = misfit_of(edge, rv_endo.tilt_deg, b0);
  RvOrientationFit fit{b0, 0, rv_endo.tilt_deg, generic, generic, false, false, false};
  // A grid (2 degrees, 1 mm) over the ranges, then one of 1 degree and
  // 0.05 mm about its best. Each value is a whole multiple of its step.
  const auto values = [](double centre, double reach, double low, double high, double step)
  {
    std::vector<double> v;
    for (long i = std::lround(std::ceil(std::max(low, centre - reach) / step - 1e-9));
         i * step <= std::min(high, centre + reach) + 1e-9; ++i)
      v.push_back(i * step);
    return v;
  };
  for (const bool around : {false, true})
  {
    const RvOrientationFit centre = fit;
    const double angle_step = around ? 1 : 2, width_step = around ? 0.05 : 1;
    const double angle_reach = around ? 2 : 1e9, width_reach = around ? 1 : 1e9;
    for (double turn :
         values(centre.turn_deg, angle_reach, -largest_rv_turn_deg, largest_rv_turn_deg, angle_step))
    {
      const std::vector<Vec3> points = turned_back(edge, turn);
      for (double tilt : values(centre.tilt_deg, angle_reach, -largest_rv_tilt_deg,
                                largest_rv_tilt_deg, angle_step))
        for (double width :
             values(centre.tangential_mm, width_reach, lowest, highest, width_step))
          if (const double m = misfit_of(points, tilt, width); m < fit.misfit_mm)
            fit = {width,
                   turn,
                   tilt,
                   generic,
                   m,
                   width - lowest < 1e-9 || highest - width < 1e-9,
                   largest_rv_turn_deg - std::abs(turn) < 1e-9,
                   largest_rv_tilt_deg - std::abs(tilt) < 1e-9};
    }
  }
  if (fit.width_at_bound || fit.turn_at_bound || fit.tilt_at_bound)
    spdlog::warn("the RV pools ask for an RV {:.1f} mm wide, turned by {:.0f} and tilted by "
                 "{:.0f} degrees, at the bound of those tried: check the pools (pools/) or set "
                 "fit.rv_orientation_from_pools = false",
                 fit.tangential_mm, fit.turn_deg, fit.tilt_deg);
  spdlog::info("RV cavity {:.1f} mm wide (semi-axis; the generic {:.1f} mm), turned by {:.0f} "
               "and tilted by {:.0f} degrees: the RV pools' edge {:.2f} mm from it on average "
               "(the generic shape: {:.2f} mm)",
               fit.tangential_mm, b0, fit.turn_deg, fit.tilt_deg, fit.misfit_mm,
               fit.misfit_generic_mm);
  return fit;
}
} // namespace heart
