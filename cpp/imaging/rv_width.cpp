#include "imaging/rv_width.h"

#include <algorithm>
#include <cmath>
#include <spdlog/spdlog.h>

namespace heart
{
RvWidthFit fit_rv_width(const CineExamination& exam, const BloodPools& pools, int phase,
                        const AffineMap& placement, const Ellipsoid& rv_endo,
                        const Ellipsoid& lv_epi)
{
  // A pixel at generic x, at (x', y', z') in rv_endo's own axes, on a slice
  // that cuts the LV cavity, is in the cavity of width b when it is outside
  // the LV epicardium and (y' / b)^2 < q, q = 1 - the other two terms of rv_endo: for b above
  // |y'| / sqrt(q).
  struct Entry
  {
    double width, area_mm2;
    bool pool;
  };
  std::vector<Entry> entries;
  double never_inside = 0; // pool area no width reaches
  const AffineMap to_generic = placement.inverse();
  const auto& [a, b0, c] = rv_endo.semi_axes;
  for (std::size_t k = 0; k < exam.short_axis.size(); ++k)
  {
    if (!cuts_lv_cavity(pools, k, phase))
      continue;
    const SliceGeometry& g = exam.short_axis[k].geometry;
    const auto& labels = pools.short_axis[k].labels[phase];
    const double area = g.spacing[0] * g.spacing[1];
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
      {
        const Vec3 x = to_generic(g.point(i, j));
        const bool pool = labels[i + j * g.size[0]] == rv_pool;
        const Vec3 body = rv_endo.body(x);
        const double q = 1 - std::pow(body[0] / a, 2) - std::pow(body[2] / c, 2);
        if (q > 0 && lv_epi.rho(x) > 1)
          entries.push_back({std::abs(body[1]) / std::sqrt(q), area, pool});
        else if (pool)
          never_inside += area;
      }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& p, const Entry& q) { return p.width < q.width; });

  // The misfit at width b: the pool's pixels not yet in, the others already in.
  const double lowest = 0.5 * b0, highest = 1.5 * b0;
  const auto misfit_at = [&](double width)
  {
    double m = never_inside;
    for (const Entry& e : entries)
      if ((e.width < width) != e.pool)
        m += e.area_mm2;
    return m;
  };
  double misfit = misfit_at(lowest), best = misfit, best_width = lowest;
  bool at_bound = true; // the best widths reach one of the bounds
  auto e = std::upper_bound(entries.begin(), entries.end(), lowest,
                            [](double w, const Entry& p) { return w < p.width; });
  for (; e != entries.end() && e->width < highest; ++e)
  {
    misfit += e->pool ? -e->area_mm2 : e->area_mm2;
    // Every width up to the next pixel's gives this misfit: take the middle.
    const double next
        = std::next(e) != entries.end() ? std::min(std::next(e)->width, highest) : highest;
    if (misfit < best && next > e->width)
      best = misfit, best_width = 0.5 * (e->width + next), at_bound = next == highest;
  }
  const RvWidthFit fit{best_width, misfit_at(b0), best, at_bound};
  if (at_bound)
    spdlog::warn("the RV pools ask for an RV cavity at the bound of the widths tried ({:.1f} to "
                 "{:.1f} mm): check the pools (pools/) or set fit.rv_width_from_pools = false",
                 lowest, highest);
  spdlog::info("RV cavity {:.1f} mm wide (semi-axis; the generic {:.1f} mm): its sections off "
               "the RV pools by {:.0f} mm^2 (the generic width: {:.0f} mm^2)",
               fit.tangential_mm, b0, fit.misfit_mm2, fit.misfit_generic_mm2);
  return fit;
}
} // namespace heart
