#include "geometry/anatomy_volumes.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace heart
{
namespace
{
using Interval = std::optional<std::pair<double, double>>;

/// The z the ellipsoid holds on the line (x, y): rho < 1, a quadratic
/// A dz^2 + B dz + C < 0 in dz = z - centre z (body's turn written out).
Interval inside_on_line(const Ellipsoid& e, double x, double y)
{
  const double t = e.tilt_deg * M_PI / 180, c = std::cos(t), s = std::sin(t);
  const double dx = x - e.centre[0], dy = y - e.centre[1];
  const auto [a0, a1, a2] = e.semi_axes;
  const double A = std::pow(s / a1, 2) + std::pow(c / a2, 2);
  const double B = 2 * c * s * dy * (1 / (a2 * a2) - 1 / (a1 * a1));
  const double C = std::pow(dx / a0, 2) + std::pow(c * dy / a1, 2) + std::pow(s * dy / a2, 2) - 1;
  const double discriminant = B * B - 4 * A * C;
  if (discriminant <= 0)
    return std::nullopt;
  const double r = std::sqrt(discriminant);
  return std::pair{e.centre[2] + (-B - r) / (2 * A), e.centre[2] + (-B + r) / (2 * A)};
}

bool holds(const Interval& i, double z) { return i and i->first < z and z < i->second; }
} // namespace

AnatomyVolumes anatomy_volumes(const GenericAnatomy& g, double h_mm)
{
  std::vector<const Ellipsoid*> all = {&g.lv_endo, &g.lv_epi};
  if (g.biventricular())
    all.insert(all.end(), {&*g.rv_endo, &*g.rv_epi});
  // Every ellipsoid lies within its largest semi-axis of its centre.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const Ellipsoid* e : all)
    for (int i = 0; i < 2; ++i)
    {
      const double reach = *std::ranges::max_element(e->semi_axes);
      lo[i] = std::min(lo[i], e->centre[i] - reach);
      hi[i] = std::max(hi[i], e->centre[i] + reach);
    }
  const int nx = static_cast<int>(std::ceil((hi[0] - lo[0]) / h_mm)),
            ny = static_cast<int>(std::ceil((hi[1] - lo[1]) / h_mm));
  AnatomyVolumes v{0, 0, 0};
  std::vector<double> ends;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
    {
      const double x = lo[0] + (i + 0.5) * h_mm, y = lo[1] + (j + 0.5) * h_mm;
      Interval on[4];
      ends.assign(1, g.base_z);
      for (std::size_t k = 0; k < all.size(); ++k)
        if ((on[k] = inside_on_line(*all[k], x, y)))
          ends.insert(ends.end(), {on[k]->first, on[k]->second});
      std::ranges::sort(ends);
      // Between consecutive ends every region either holds the line or not.
      for (std::size_t k = 0; k + 1 < ends.size() and ends[k + 1] <= g.base_z; ++k)
      {
        const double z = 0.5 * (ends[k] + ends[k + 1]), length = ends[k + 1] - ends[k];
        const bool lv_cavity = holds(on[0], z), rv_cavity = holds(on[2], z) and !holds(on[1], z);
        v.lv_cavity += lv_cavity * length;
        v.rv_cavity += rv_cavity * length;
        v.wall += ((holds(on[1], z) or holds(on[3], z)) and !lv_cavity and !rv_cavity) * length;
      }
    }
  const double column = h_mm * h_mm;
  return {v.lv_cavity * column, v.rv_cavity * column, v.wall * column};
}
} // namespace heart
