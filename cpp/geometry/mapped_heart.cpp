#include "geometry/mapped_heart.h"
#include "geometry/fibres.h"
#include "io/units.h"

namespace heart
{
void map_heart_model(HeartModel& model, const AffineMap& map, double endo_deg, double epi_deg)
{
  auto x = model.mesh->geometry().x();
  for (std::size_t n = 0; n < x.size() / 3; ++n)
  {
    const Vec3 y = map({x[3 * n] / units::mm, x[3 * n + 1] / units::mm, x[3 * n + 2] / units::mm});
    for (int k = 0; k < 3; ++k)
      x[3 * n + k] = y[k] * units::mm;
  }
  const Vec3 base = map((1 / units::mm) * model.base_point);
  model.base_point = units::mm * base;
  model.base_normal = map.normal(model.base_normal);
  compute_fibres_by_segment(model, endo_deg, epi_deg);
}
} // namespace heart
