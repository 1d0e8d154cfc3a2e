#pragma once
// Affine refinement of the heart's placement (paper section 4.3): the affine
// map of patient space that best superimposes an image rasterised from the
// placed model on the cine slices, by normalised cross-correlation (ITK's
// registration v4).
//
// The moving image is a 3D image of the model on a fine grid, smoothed; the
// fixed "image" is the set of slice pixels near the heart, each slice a
// one-voxel-thick 3D image sampled at its pixel centres
// (SetFixedSampledPointSet). The 3D model against 2D slices then needs no
// re-rasterising: the metric samples the moving image at the mapped pixel
// centres, with its gradient, and every slice keeps its own correlation
// (scanners' intensities differ from slice to slice), the slices' metrics
// averaged. The map is a full affine (12 parameters): it recovers a known
// affine of 4 % scales, 4 degrees and 4 mm from the shared examination's
// sparse stack to half a pixel (tests/test_affine_registration.cpp), not
// better, as the stack leaves the correlation flat along some parameters.
// On the real examination the two-tone model (no trabeculae, papillary
// muscles, fat nor atria) correlates best with the heart moved away from
// the analyst's contours; the fit leaves it off by default (README).
#include "geometry/affine_map.h"
#include "imaging/cine_examination.h"
#include <string>

namespace heart
{
/// An image on a grid along the patient axes: voxel (i, j, k) centred at
/// origin + spacing * (i, j, k), value at i + size[0] * (j + size[1] * k).
struct VolumeImage
{
  Vec3 origin;
  double spacing;
  std::array<int, 3> size;
  std::vector<float> values;
  std::vector<unsigned char> heart; ///< 1 where the voxel holds myocardium or blood
};

/// Where the model is: the affine's centre, and its basal plane (the normal
/// towards the atria), beyond which no pixel is compared: the model has no
/// atria nor great vessels, whose blood beside its open base it would take
/// for background.
struct ModelFrame
{
  Vec3 centre, base_point, base_normal;
};

struct AffineRegistrationOptions
{
  int iterations;      ///< 0: no refinement
  double smoothing_mm; ///< Gaussian sigma on the moving image
  double step_mm;      ///< the optimiser's first step
  /// Only the pixels mapped within this distance of the model's heart are
  /// compared: the model knows nothing of what surrounds the heart.
  double band_mm;
};

struct AffineRegistration
{
  /// Patient (mm) to patient (mm): where the model should go.
  AffineMap map;
  /// The mean over the slices of ITK's correlation metric, -NCC^2, at the
  /// start and at the end (lower is better).
  double metric_before, metric_after;
  int iterations;
  std::string stop; ///< the optimiser's stop condition
};

/// Registers the model image to the slices' pixels of `phase` within
/// `band_mm` of the model's heart and below its base. Serial ITK in one
/// thread on every rank: the same result on any number of ranks.
AffineRegistration register_affine(const VolumeImage& model, const CineExamination& exam,
                                   int phase, const ModelFrame& frame,
                                   const AffineRegistrationOptions& options);
} // namespace heart
