#pragma once
// The model of the estimation (in the manner of Verdandi): the beat of
// HeartBeat from the preloaded state, seen through an observation operator
// H (the displacement at points, the cavity volumes) at the observation
// times; with the tangent of every step, the derivatives of what H sees in
// the parameters theta (sigma_0 per group of segments).
#include "assimilation/observations.h"
#include "assimilation/point_observation.h"
#include "assimilation/segment_parameters.h"
#include "geometry/vec3.h"
#include "mechanics/heart_beat.h"

#include <functional>
#include <map>
#include <optional>

namespace heart
{
class ObservedBeat
{
public:
  /// What `observations` measure (where and when) is what is predicted: of
  /// each displacement, its three components or, with
  /// observation.components = "normal", its component along the surface's
  /// outward normal at the point. An InputError if an observation time is
  /// not a time step of the beat, a point lies outside the heart (or off
  /// its surface, for normal components), or the RV is observed without an
  /// RV. Without estimation.groups there are no parameters (a truth beat).
  ObservedBeat(const HeartModel& model, const Config& config, const Observations& observations);

  /// The observed values, in the order of the predictions' values.
  const std::vector<double>& measured() const { return _measured; }

  struct Prediction
  {
    std::vector<double> values; ///< in the order of measured()
    /// d values / d theta_j (per kPa), one vector per parameter, with tangents
    std::vector<std::vector<double>> derivatives;
  };

  /// Called after every step with the state and its tangents (none without).
  using StepObserver = std::function<void(const BeatState&, const std::vector<BeatState>&)>;

  /// The beat with sigma_0 = theta (kPa per group), or, when theta is
  /// empty, with the contractility it has (as configured until a theta is
  /// given); with the tangents, the derivatives too. A
  /// ComputationError if a step fails even after halving. Collective.
  Prediction predict(const std::vector<double>& theta, bool with_tangents,
                     const StepObserver& observer = {});

  const SegmentParameters& parameters() const;
  const HeartBeat& beat() const { return _beat; }

private:
  HeartBeat _beat;
  std::optional<SegmentParameters> _parameters;
  BeatState _preloaded;
  double _dt;
  int _halvings, _steps;
  /// Observation rows by the step that ends at their time.
  std::map<int, std::vector<std::size_t>> _displacement_rows, _volume_rows;
  std::vector<std::size_t> _point_of_row;
  std::unique_ptr<PointObservation> _points;
  /// Per point, the unit normal its displacement is observed along; empty
  /// when all three components are.
  std::vector<Vec3> _normals;
  std::vector<double> _measured; ///< mm and ml, as observed
  /// What the displacements are measured from, at each point (3 per point),
  /// and the cavity volumes (LV, RV).
  std::vector<double> _origin;
  std::array<double, 2> _volume_origin = {0, 0};
  std::vector<std::size_t> _volume_offset; ///< of each volume row in the values
  std::vector<bool> _rv_observed;
};
} // namespace heart
