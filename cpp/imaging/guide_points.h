#pragma once
// An analyst's contour points of one frame (GPFile_NNN.txt: x, y, z in
// patient coordinates (mm), contour type, slice id, weight, time frame), the
// reference the fit is measured against.
#include "geometry/heart_surfaces.h"
#include "geometry/vec3.h"
#include "imaging/slice_geometry.h"
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace heart
{
struct GuidePoints
{
  /// Per HeartSurface: the points of its contours (short and long axis).
  std::array<std::vector<Vec3>, 4> surface;
  /// Per HeartSurface: the slice id of each point (SliceInfoFile.txt's).
  std::array<std::vector<int>, 4> slice;
};

/// The frame's file in `folder`: GPFile_NNN.txt, NNN = frame, three digits.
std::filesystem::path guide_point_file(const std::filesystem::path& folder, int frame);

/// Reads the frame's file `GPFile_NNN.txt` (NNN = frame, three digits) in
/// `folder`. Valve, insertion and apex points are not contours and are left
/// out. A missing or malformed file is an InputError naming it and the line.
GuidePoints read_guide_points(const std::filesystem::path& folder, int frame);

/// The points as they lie once the slices they were drawn on have moved
/// from `acquired` to `corrected` (breath-hold corrections, in-plane): a
/// point within half a slice's thickness of its plane, the nearest such
/// slice's, moves with it; a point on no slice stays. An analyst draws on
/// the slices as acquired; the fitted heart lies where the corrected slices
/// put it.
GuidePoints moved_with_slices(const GuidePoints& points, const std::vector<SliceGeometry>& acquired,
                              const std::vector<SliceGeometry>& corrected);

/// The end-systolic frame of the analyst's contours: of the frames 1 to
/// frames - 1 that have a file, the one whose LV endocardial points lie
/// nearest their centroid (RMS), the smallest LV cavity drawn; nullopt if
/// no such frame has a file.
std::optional<int> end_systolic_frame(const std::filesystem::path& folder, int frames);
} // namespace heart
