#include "synthesis/synthetic_mri.h"
#include "imaging/cine_contrast.h"
#include "synthesis/slice_rasteriser.h"

#include <cmath>
#include <fmt/format.h>
#include <random>

namespace heart
{
SyntheticMriOptions SyntheticMriOptions::from_config(const Config& c)
{
  return {c.real("image.pixel_mm"),
          c.real("image.field_mm"),
          c.real("image.slice_thickness_mm"),
          c.real("image.slice_spacing_mm"),
          static_cast<int>(c.integer("image.short_axis_slices")),
          static_cast<int>(c.integer("image.long_axis_slices")),
          c.real("image.noise"),
          static_cast<unsigned>(c.integer("image.seed")),
          static_cast<int>(c.integer("image.samples")),
          c.real("image.tag_spacing_mm"),
          c.real("image.tag_t1_ms"),
          c.real("image.breath_hold_mm")};
}

SlicePlan plan_slices(const HeartFrame& frame, const SyntheticMriOptions& o)
{
  const Vec3 axis = normalised(frame.lv_rim_centre - frame.apex);
  const Vec3 rv = normalised(frame.rv_direction - dot(frame.rv_direction, axis) * axis);
  const Vec3 middle = 0.5 * (frame.lv_rim_centre + frame.apex);
  const int pixels = static_cast<int>(std::lround(o.field_mm / o.pixel_mm));
  const auto plane = [&](const Vec3& centre, const Vec3& row, const Vec3& column)
  { return SliceGeometry::square(centre, row, column, pixels, o.pixel_mm, o.thickness_mm); };
  std::seed_seq seeds{o.seed, 2u};
  std::mt19937 random(seeds);
  // Spreads times a standard normal: no breath-holds is no distribution of
  // zero spread, which the standard does not allow.
  std::normal_distribution<double> standard;
  const auto shift = [&](const SliceGeometry& g)
  {
    if (!(o.breath_hold_mm > 0))
      return Vec3{0, 0, 0};
    const double column = standard(random), row = standard(random); // in this order
    return (o.breath_hold_mm * row) * g.row + (o.breath_hold_mm * column) * g.column;
  };
  SlicePlan plan;
  for (int k = 0; k < o.short_axis_slices; ++k)
  {
    const double along = (k - 0.5 * (o.short_axis_slices - 1)) * o.spacing_mm;
    plan.short_axis.push_back(plane(middle + along * axis, rv, cross(axis, rv)));
    plan.short_axis_shift.push_back(shift(plan.short_axis.back()));
  }
  for (int k = 0; k < o.long_axis_slices; ++k)
  {
    const double angle = M_PI * k / o.long_axis_slices;
    const Vec3 in_plane = std::cos(angle) * rv + std::sin(angle) * cross(axis, rv);
    plan.long_axis.push_back(plane(middle, in_plane, -1.0 * axis));
    plan.long_axis_shift.push_back(shift(plan.long_axis.back()));
  }
  return plan;
}

namespace
{
/// A SPAMM grid of the slice's two in-plane directions, 1 on the crests.
double tag_grid(const SliceGeometry& g, const Vec3& x, double spacing)
{
  const Vec3 d = x - g.origin;
  const double k = 2 * M_PI / spacing;
  return 0.25 * (1 + std::cos(k * dot(d, g.row))) * (1 + std::cos(k * dot(d, g.column)));
}

/// The slice's images with the heart at `shift` from where `g` puts it.
CineSlice image_slice(const std::vector<HeartShape>& frames, const std::vector<double>& t_ms,
                      const SliceGeometry& nominal, const Vec3& shift,
                      const std::string& description, bool tagged, const SyntheticMriOptions& o,
                      std::seed_seq seeds)
{
  SliceGeometry g = nominal;
  g.origin = nominal.origin - shift;
  std::mt19937 random(seeds);
  std::normal_distribution<double> standard; // times o.noise, which may be 0
  CineSlice slice;
  slice.source = description;
  slice.description = description;
  slice.geometry = nominal;
  slice.trigger_ms = t_ms;
  for (std::size_t f = 0; f < frames.size(); ++f)
  {
    // The tags' contrast relaxes towards the untagged magnetisation with T1.
    const double remaining = std::exp(-(t_ms[f] - t_ms.front()) / o.tag_t1_ms);
    const auto modulation = [&](const Vec3& x)
    { return tagged ? remaining * tag_grid(g, x, o.tag_spacing_mm) + 1 - remaining : 1.0; };
    const SliceContents c = rasterise(frames[f], g, o.samples, modulation);
    std::vector<float> frame(c.blood.size());
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
      {
        const std::size_t p = i + static_cast<std::size_t>(j) * g.size[0];
        const VoxelFractions v = VoxelFractions::of(c.blood[p], c.myocardium[p]);
        const double signal
            = tagged ? TaggedContrast::blood * v.blood
                           + TaggedContrast::myocardium * c.myocardium_field[p]
                           + TaggedContrast::background * v.rest * modulation(g.point(i, j))
                     : CineContrast::signal(v);
        // Rician: the magnitude of the signal with noise in both channels,
        // the imaginary one drawn first.
        const double imaginary = o.noise * standard(random);
        const double real = signal + o.noise * standard(random);
        frame[p] = static_cast<float>(std::hypot(real, imaginary));
      }
    slice.frames.push_back(std::move(frame));
  }
  return slice;
}

/// Each slice is imaged by one rank (its own seeded noise, whatever the
/// number of ranks) and sent to all.
CineExamination image_planes(const std::vector<HeartShape>& frames,
                             const std::vector<double>& t_ms, const SlicePlan& plan, bool tagged,
                             const SyntheticMriOptions& o, MPI_Comm comm)
{
  int rank, ranks;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::string kind = tagged ? "tagged" : "cine";
  CineExamination exam;
  int index = 0;
  const auto image = [&](const SliceGeometry& g, const Vec3& shift, const std::string& axis, int k)
  {
    const std::string description = fmt::format("synthetic {} {} {}", kind, axis, k + 1);
    const int owner = index % ranks;
    CineSlice slice
        = owner == rank
              ? image_slice(frames, t_ms, g, shift, description, tagged, o,
                            std::seed_seq{o.seed, unsigned(tagged), unsigned(index)})
              : CineSlice{description, description, g, t_ms,
                          std::vector<std::vector<float>>(
                              frames.size(), std::vector<float>(std::size_t(g.size[0]) * g.size[1]))};
    for (std::vector<float>& frame : slice.frames)
      MPI_Bcast(frame.data(), static_cast<int>(frame.size()), MPI_FLOAT, owner, comm);
    ++index;
    return slice;
  };
  for (std::size_t k = 0; k < plan.short_axis.size(); ++k)
    exam.short_axis.push_back(image(plan.short_axis[k], plan.short_axis_shift[k], "short axis", k));
  for (std::size_t k = 0; k < plan.long_axis.size(); ++k)
    exam.long_axis.push_back(image(plan.long_axis[k], plan.long_axis_shift[k], "long axis", k));
  exam.short_axis_normal = plan.short_axis.front().normal;
  return exam;
}
} // namespace

SyntheticMri image_beat(const std::vector<HeartShape>& frames, const std::vector<double>& t_ms,
                        const SlicePlan& plan, const SyntheticMriOptions& options, MPI_Comm comm)
{
  return {image_planes(frames, t_ms, plan, false, options, comm),
          image_planes(frames, t_ms, plan, true, options, comm)};
}
} // namespace heart
