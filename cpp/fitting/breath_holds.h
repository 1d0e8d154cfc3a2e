#pragma once
// The breath-hold correction of a cine's slices (beyond the paper): each
// slice of an examination is acquired in a breath-hold of its own, and the
// heart lies a few mm elsewhere in each. A slice's shift is what moves its
// edges onto the fitted heart (DeformableFit::slice_shifts), less what one
// translation of the whole heart explains: where the heart lies is the
// placement's, and the slices' shifts are the differences between them.
#include "fitting/deformable_fit.h"
#include "geometry/vec3.h"
#include "imaging/blood_pools.h"
#include "imaging/cine_examination.h"

#include <optional>
#include <string>
#include <vector>

namespace heart
{
/// A slice's breath-hold correction so far.
struct SliceShift
{
  std::string slice;     ///< its description
  bool found = false;    ///< whether any round found a shift
  Vec3 shift = {0, 0, 0}; ///< mm, in the slice's plane, the sum of the rounds'
};

/// The translation T of the whole heart that explains the slices' in-plane
/// shifts t_k best: sum |P_k (t_k - T)|^2 least, P_k the projection on slice
/// k's plane (normal n_k), so (sum P_k) T = sum P_k t_k. Slices of one
/// orientation alone (a short-axis stack) leave T along their normal free:
/// then T is their mean shift in their plane. Fewer than three shifts
/// explain no translation: T = 0. Slices without a shift (nullopt) do not
/// count.
Vec3 common_translation(const std::vector<std::optional<Vec3>>& shifts,
                        const std::vector<Vec3>& normals);

/// One round of corrections: each slice of `exam` (short axis, then long
/// axis) with a shift found at `phase` is moved by it, less the common
/// translation, in its plane, and its correction added to `total` (one per
/// slice; made on the first round when empty). Collective.
void correct_slice_shifts(const DeformableFit& deform, CineExamination& exam,
                          const BloodPools& pools, int phase, std::vector<SliceShift>& total);
} // namespace heart
