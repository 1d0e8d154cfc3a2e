#pragma once
// The fitted heart followed through the cardiac cycle (paper section 4.5):
// each phase fitted by the deformable model from where the one before left
// it, giving the cavity volumes of every phase and the motion of the surface
// nodes, in the observations format of `heart estimate`.
#include "assimilation/observations.h"
#include "fitting/deformable_fit.h"
#include "geometry/cavity_volumes.h"
#include "geometry/heart_surfaces.h"
#include <dolfinx/io/XDMFFile.h>
#include <functional>

namespace heart
{
struct TrackedMotion
{
  std::vector<Volumes> volumes; ///< per phase
  /// From the second phase on, at its time: the cavity volumes' changes and
  /// the surface nodes' displacements from the first (rows on rank 0).
  Observations observations;
  /// Per phase, how many times stiffer than the tracking's model it was
  /// fitted (1, or 2, 4, 8 where a softer fit turned elements inside out).
  std::vector<double> stiffening;
};

/// Tracks phases 1, 2, ... from the model as fitted to phase 0 (which it
/// keeps: the mesh is back at phase 0 on return), `iterations` per phase,
/// writing each phase's displacement from phase 0 into `motion` (which holds
/// the mesh), at the phases' times `phase_ms`, and observing the nodes of the
/// `observed` surfaces at their places in `reference` (node coordinates as
/// the mesh's geometry holds them: the heart the beat starts from, the
/// fitted one or the unloaded one). `prepare`, if given, is called before
/// each later phase's fit with the mesh at the phase before, to give
/// `deform` that phase's point targets (the base's points followed on the
/// long-axis slices, an analyst's points); they are cleared on return, and
/// `deform` is left at rest in the last phase (a fit after this one starts
/// with restart_from).
/// `at_phase`, if given, is called with the mesh at each phase. Collective.
TrackedMotion track_motion(DeformableFit& deform, HeartModel& model, const CineExamination& exam,
                           const BloodPools& pools, int iterations,
                           const std::vector<double>& phase_ms,
                           const std::vector<HeartSurface>& observed,
                           std::span<const double> reference, dolfinx::io::XDMFFile& motion,
                           const std::function<void(int phase)>& prepare = {},
                           const std::function<void(int phase)>& at_phase = {});
} // namespace heart
