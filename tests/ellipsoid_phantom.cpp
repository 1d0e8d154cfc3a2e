#include "ellipsoid_phantom.h"

#include <cmath>
#include <fmt/format.h>
#include <random>

namespace heart
{
GenericAnatomy phantom_anatomy(const GenericAnatomy& anatomy, const PhantomOptions& options,
                               int phase)
{
  const double s = std::sin(M_PI * phase / options.phases);
  const double scale = 1 - options.contraction * s * s;
  GenericAnatomy a = anatomy;
  for (double& axis : a.lv_endo.semi_axes)
    axis *= scale;
  if (a.rv_endo)
    for (double& axis : a.rv_endo->semi_axes)
      axis *= scale;
  return a;
}

namespace
{
double intensity(const GenericAnatomy& a, const Vec3& p)
{
  using I = CineContrast;
  if (p[2] > a.base_z)
    return I::background;
  if (a.lv_endo.rho(p) < 1)
    return I::blood;
  if (a.lv_epi.rho(p) < 1)
    return I::myocardium;
  if (a.rv_endo && a.rv_endo->rho(p) < 1)
    return I::blood;
  if (a.rv_epi && a.rv_epi->rho(p) < 1)
    return I::myocardium;
  return I::background;
}

CineSlice render_slice(const GenericAnatomy& anatomy, const PhantomOptions& o,
                       const SliceGeometry& geometry, const std::string& description,
                       std::mt19937& random)
{
  const AffineMap to_generic = o.map.inverse();
  std::normal_distribution<double> standard; // times o.noise, which may be 0
  CineSlice slice;
  slice.source = description;
  slice.description = description;
  slice.geometry = geometry;
  for (int phase = 0; phase < o.phases; ++phase)
  {
    const GenericAnatomy a = phantom_anatomy(anatomy, o, phase);
    std::vector<float> frame(static_cast<std::size_t>(o.pixels) * o.pixels);
    for (int j = 0; j < o.pixels; ++j)
      for (int i = 0; i < o.pixels; ++i)
        frame[i + j * o.pixels] = static_cast<float>(
            intensity(a, to_generic(geometry.point(i, j))) + o.noise * standard(random));
    slice.frames.push_back(std::move(frame));
    slice.trigger_ms.push_back(1000.0 * phase / o.phases);
  }
  return slice;
}
} // namespace

CineExamination render_phantom(const GenericAnatomy& anatomy, const PhantomOptions& o)
{
  std::mt19937 random(o.seed);
  const Vec3 ex = normalised(o.map.linear({1, 0, 0})), ez = normalised(o.map.linear({0, 0, 1}));
  const Vec3 ey = cross(ez, ex);
  const auto plane = [&](const Vec3& centre, const Vec3& row, const Vec3& column)
  { return SliceGeometry::square(centre, row, column, o.pixels, o.pixel_mm, o.pixel_mm); };
  CineExamination exam;
  exam.short_axis_normal = ez;
  // Short axis: from 10 % above the LV apex to 5 mm below the base.
  const double apex = anatomy.lv_apex_z(), top = anatomy.base_z - 5;
  for (int k = 0; k < o.short_axis_slices; ++k)
  {
    const double z = apex + 0.1 * (top - apex) + (0.9 * (top - apex)) * k / (o.short_axis_slices - 1);
    exam.short_axis.push_back(render_slice(anatomy, o, plane(o.map({0, 0, z}), ex, ey),
                                           fmt::format("phantom short axis {}", k + 1), random));
  }
  // Long axis: planes through the axis, centred on the cavity.
  const double middle = 0.5 * (apex + anatomy.base_z);
  for (int k = 0; k < o.long_axis_slices; ++k)
  {
    const double angle = M_PI * k / o.long_axis_slices;
    const Vec3 in_plane = std::cos(angle) * ex + std::sin(angle) * ey;
    exam.long_axis.push_back(render_slice(anatomy, o, plane(o.map({0, 0, middle}), in_plane, -1.0 * ez),
                                          fmt::format("phantom long axis {}", k + 1), random));
  }
  return exam;
}
} // namespace heart
