#pragma once
// The unloaded heart: the reference configuration whose passive inflation to
// the atrial pressures (HeartBeat::preload, as every beat starts) is the
// heart the images show at end-diastole. The images show a loaded heart;
// taken as the reference, it is inflated once more by the beat.
//
// The backward displacement method (Bols et al. 2013, J Comput Appl Math
// 255:1-22): the fixed point of
//   X_k+1 = X_k - omega_k r_k,   r_k = X_k + u(X_k) - x,
// x the imaged nodes and u(X) the preload's displacement of the heart whose
// nodes are X (its base plane and fibres made on X as a mesh read from a
// file has them), with Aitken's relaxation omega_k (Irons and Tuck 1969).
#include "geometry/heart_model.h"
#include "io/config.h"
#include <vector>

namespace heart
{
struct Unloading
{
  /// Per iteration: the largest distance (mm) of a preloaded node from its
  /// imaged place, and the relaxation of the update that followed.
  std::vector<double> misfit_mm, relaxation;
};

/// Moves the model's nodes from the imaged heart (with the base plane and
/// fibres of its nodes, as fitted or read) to the unloaded one, with the
/// base plane and fibres of the unloaded heart, for the beat of
/// `config`; fit.unload_iterations and fit.unload_tolerance_mm bound the
/// iteration. A ComputationError, naming the iteration, if a preload fails
/// or the tolerance is not reached. Collective.
Unloading unload(HeartModel& model, const Config& config);
} // namespace heart
