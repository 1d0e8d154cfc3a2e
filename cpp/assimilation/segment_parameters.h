#pragma once
// The estimated parameters (paper section 6): theta_j = sigma_0 (kPa) of
// group j, a set of segments (AHA 1-17, 18 the RV free wall). The field is
//   sigma_0 = sum_j theta_j chi_j + (the configured sigma_0 outside every group),
// chi_j the indicator of group j's cells, and k_0 = k0_ratio sigma_0 follows
// it unless estimation.k0_follows_sigma0 is false. Both are linear in theta,
// so their derivatives (the tangent's directions) are constant.
#include "io/config.h"
#include "mechanics/heart_beat.h"

#include <mpi.h>
#include <string>
#include <vector>

namespace heart
{
class SegmentParameters
{
public:
  /// estimation.groups, checked: an InputError for an empty list, an empty
  /// group, a label that is not a segment, a segment in two groups or a group
  /// with no material point in the mesh (its sigma_0 could not be seen).
  /// `segment_of_dofs`: the segment of each material point (dof of the
  /// law's quadrature space) on this process of `comm`. Collective.
  SegmentParameters(const Config& config, std::vector<int> segment_of_dofs, MPI_Comm comm);

  std::size_t size() const { return _groups.size(); }
  const std::vector<std::vector<int>>& groups() const { return _groups; }
  /// "AHA 1-6, 8-12" and the like, for reports.
  std::string name(std::size_t j) const;

  /// sigma_0 and k_0 per dof (Pa) for theta (kPa per group).
  std::pair<std::vector<double>, std::vector<double>> fields(const std::vector<double>& theta) const;

  /// d sigma_0 / d theta_j and d k_0 / d theta_j per dof (Pa per kPa).
  const std::vector<ContractilityDirection>& directions() const { return _directions; }

  /// estimation.initial_kpa, one value per group (a single value for all), checked
  /// against the bounds.
  std::vector<double> initial(const Config& config) const;

private:
  std::vector<std::vector<int>> _groups;
  std::vector<int> _group_of_dof; ///< -1 outside every group
  std::vector<double> _sigma0, _k0; ///< configured, Pa
  double _k0_ratio;
  bool _k0_follows;
  std::vector<ContractilityDirection> _directions;
};
} // namespace heart
