#pragma once
// The base of the heart followed through the cycle on the long-axis slices.
// Pulled along the surfaces' normals towards the edges, the deformable model
// cannot see a wall slide along itself, so that the tracked base stays where
// it was while the valve planes descend towards the apex at systole (13 mm
// on the shared examination, by the analyst's mitral points). Instead, the
// points where the long-axis slices cut the base are followed by block
// matching (imaging/patch_tracking) from phase to phase, and every node of
// the base is pulled by their motion, averaged with Gaussian weights of the
// distance (fitting/pull_spreading's GaussianMean). Matches from phase to
// phase drift (7 mm over the shared cycle): each point is followed forwards
// from the first phase and backwards from the first phase of the next cycle
// (the same image), and the two tracks are blended linearly in the phase,
// so that the cycle closes.
#include "fitting/deformable_fit.h"
#include "imaging/cine_examination.h"
#include "io/config.h"

namespace heart
{
struct AnnulusTrackingOptions
{
  double patch_mm;        ///< side of the matched patch; 0: no annulus tracking
  double search_mm;       ///< reach of the match from one phase to the next
  double min_correlation; ///< weaker matches are dropped, and the point with them
  double spread_mm;       ///< standard deviation of the weights of the points' motion
  double force_kpa_per_mm; ///< pull on the base's nodes per mm from their targets
  double slice_reach_mm;  ///< the base nodes within this distance of a slice are followed on it

  /// The [fit] keys.
  static AnnulusTrackingOptions from_config(const Config& config);
};

class AnnulusTracking
{
public:
  /// The points where the long-axis slices cut the model's base, as the
  /// mesh is now (the first phase's fit): the projections on each slice of
  /// the base's nodes within reach of it, followed through every phase.
  /// Collective.
  AnnulusTracking(const HeartModel& model, const CineExamination& exam,
                  const AnnulusTrackingOptions& options);

  /// A target for each owned node of the base: where it is now (the mesh at
  /// phase - 1) moved as the points near it moved from phase - 1 to `phase`;
  /// none where no point is followed at both.
  std::vector<PointTarget> advance(const HeartModel& model, int phase) const;

  /// The points followed at `phase` (on every rank).
  std::size_t followed(int phase) const;

private:
  AnnulusTrackingOptions _options;
  std::vector<std::int32_t> _base_nodes;         ///< owned
  std::vector<std::vector<std::optional<Vec3>>> _tracks; ///< per point (every rank's), per phase (mm)
};
} // namespace heart
