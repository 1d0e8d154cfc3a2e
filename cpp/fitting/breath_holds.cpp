#include "fitting/breath_holds.h"
#include "geometry/affine_map.h"

#include <cmath>
#include <spdlog/spdlog.h>

namespace heart
{
Vec3 common_translation(const std::vector<std::optional<Vec3>>& shifts,
                        const std::vector<Vec3>& normals)
{
  std::array<std::array<double, 3>, 3> m{};
  Vec3 sum{0, 0, 0}, in_plane{0, 0, 0}; // of t_k, and of P_k t_k
  int count = 0;
  for (std::size_t k = 0; k < shifts.size(); ++k)
    if (shifts[k])
    {
      const Vec3& n = normals[k];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          m[i][j] += (i == j) - n[i] * n[j];
      sum = sum + *shifts[k];
      in_plane = in_plane + (*shifts[k] - dot(*shifts[k], n) * n);
      ++count;
    }
  if (count < 3)
    return {0, 0, 0};
  const AffineMap solve{m, {0, 0, 0}};
  // sum P_k is singular when every normal is the same: its determinant, of
  // order count^3 when the slices cross, is then round-off. (The shifts are
  // in their planes, so that sum P_k t_k = sum t_k.)
  if (solve.determinant() > 1e-3 * std::pow(double(count), 3))
    return solve.inverse().linear(sum);
  return (1.0 / count) * in_plane;
}

void correct_slice_shifts(const DeformableFit& deform, CineExamination& exam,
                          const BloodPools& pools, int phase, std::vector<SliceShift>& total)
{
  std::vector<CineSlice*> slices;
  for (auto* group : {&exam.short_axis, &exam.long_axis})
    for (CineSlice& slice : *group)
      slices.push_back(&slice);
  if (total.empty())
    for (const CineSlice* s : slices)
      total.push_back({s->description});
  const std::vector<std::optional<Vec3>> shifts = deform.slice_shifts(exam, pools, phase);
  std::vector<Vec3> normals;
  for (const CineSlice* s : slices)
    normals.push_back(s->geometry.normal);
  const Vec3 common = common_translation(shifts, normals);
  double largest = 0;
  int found = 0;
  for (std::size_t k = 0; k < slices.size(); ++k)
  {
    if (!shifts[k])
      continue;
    SliceGeometry& g = slices[k]->geometry;
    Vec3 t = *shifts[k] - common;
    t = dot(t, g.row) * g.row + dot(t, g.column) * g.column;
    g.origin = g.origin - t;
    total[k].shift = total[k].shift + t;
    total[k].found = true;
    largest = std::max(largest, norm(t));
    ++found;
  }
  spdlog::info("slice shifts: {} slices, corrected by up to {:.2f} mm", found, largest);
}
} // namespace heart
