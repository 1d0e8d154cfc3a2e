#pragma once
// A cine MRI examination: 2D slices, each with its geometry and one image per
// phase of the cardiac cycle, grouped into the short-axis stack and the
// long-axis slices.
#include "imaging/slice_geometry.h"
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace heart
{
struct CineSlice
{
  std::string source;      ///< the folder (or first file) it was read from, for messages
  std::string description; ///< DICOM SeriesDescription
  SliceGeometry geometry;
  std::vector<double> trigger_ms;         ///< per phase, increasing
  std::vector<std::vector<float>> frames; ///< per phase: pixel (i, j) at i + j * size[0]
  double cycle_ms = NAN; ///< the R-R interval (DICOM NominalInterval), NaN where not recorded

  int phases() const { return static_cast<int>(frames.size()); }
  float value(int phase, int i, int j) const
  {
    return frames[phase][i + static_cast<std::size_t>(j) * geometry.size[0]];
  }
};

struct CineExamination
{
  /// Parallel slices ordered along `short_axis_normal`.
  std::vector<CineSlice> short_axis;
  /// Slices whose plane contains (about) the short-axis normal.
  std::vector<CineSlice> long_axis;
  /// Unit normal of the short-axis stack: its slices' row x column.
  Vec3 short_axis_normal;

  int phases() const { return short_axis.front().phases(); }
};

/// Reads every DICOM file under `folder` (recursively; files that are not
/// DICOM are skipped), groups them into slices by ImagePositionPatient and
/// ImageOrientationPatient, orders each slice's images by TriggerTime and
/// sorts the slices into the short-axis stack and long-axis slices. A folder
/// without DICOM, a corrupt file, missing geometry tags, a slice with one
/// phase or a different number of phases from the others, or a slice neither
/// in the stack nor across it is an InputError naming the file or slice.
CineExamination read_cine_dicom(const std::filesystem::path& folder);

/// The slices of an examination read from `source` sorted into the
/// short-axis stack (the largest set of parallel slices, normals within 5
/// degrees, ordered along their normal) and the long-axis slices (normals
/// within 30 degrees of the stack's planes). Slices of different numbers of
/// phases, a slice neither in the stack nor across it, or fewer than two
/// stack slices are an InputError.
CineExamination arrange_examination(std::vector<CineSlice> slices, const std::string& source);
} // namespace heart
