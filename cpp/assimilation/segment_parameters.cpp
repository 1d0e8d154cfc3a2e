#include "assimilation/segment_parameters.h"
#include "io/units.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace heart
{
namespace
{
constexpr int segments = 18;
using units::kpa;
} // namespace

SegmentParameters::SegmentParameters(const Config& config, std::vector<int> segment_of_dofs,
                                     MPI_Comm comm)
    : _k0_ratio(config.real("active.k0_ratio")),
      _k0_follows(config.boolean("estimation.k0_follows_sigma0"))
{
  const auto& lists = config.lists("estimation.groups");
  if (lists.empty())
    throw InputError("estimation.groups is empty: give at least one group of segments, "
                     "e.g. [[1, 2, 3, 4, 5, 6]]");
  std::vector<int> group_of_segment(segments + 1, -1);
  for (std::size_t j = 0; j < lists.size(); ++j)
  {
    if (lists[j].empty())
      throw InputError(fmt::format("estimation.groups: group {} is empty", j + 1));
    std::vector<int> group;
    for (double x : lists[j])
    {
      if (x != std::round(x) or x < 1 or x > segments)
        throw InputError(fmt::format("estimation.groups: {} is not a segment (AHA 1-17, 18 the "
                                     "RV free wall)",
                                     x));
      const int s = int(x);
      if (group_of_segment[s] >= 0)
        throw InputError(fmt::format("estimation.groups: segment {} is in group {} and in "
                                     "group {}; a segment belongs to one group at most",
                                     s, group_of_segment[s] + 1, j + 1));
      group_of_segment[s] = int(j);
      group.push_back(s);
    }
    _groups.push_back(group);
  }
  const Contractility configured = configured_contractility(config, segment_of_dofs);
  _sigma0 = configured.sigma0;
  _k0 = configured.k0;
  const std::size_t n = segment_of_dofs.size();
  _group_of_dof.resize(n);
  _directions.assign(_groups.size(), {std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)});
  std::vector<long> points(_groups.size(), 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const int j = _group_of_dof[i] = group_of_segment.at(segment_of_dofs[i]);
    if (j < 0)
      continue;
    _directions[j].sigma0[i] = kpa;
    _directions[j].k0[i] = _k0_follows ? _k0_ratio * kpa : 0.0;
    ++points[j];
  }
  MPI_Allreduce(MPI_IN_PLACE, points.data(), int(points.size()), MPI_LONG, MPI_SUM, comm);
  for (std::size_t j = 0; j < _groups.size(); ++j)
    if (points[j] == 0)
      throw InputError(fmt::format("estimation.groups: group {} ({}) has no cell in this mesh, "
                                   "so no observation can depend on its sigma_0 (an LV mesh "
                                   "has no segment 18, the RV free wall)",
                                   j + 1, name(j)));
}

std::string SegmentParameters::name(std::size_t j) const
{
  // Runs of consecutive labels as ranges.
  std::vector<int> g = _groups.at(j);
  std::sort(g.begin(), g.end());
  std::vector<std::string> parts;
  for (std::size_t a = 0; a < g.size();)
  {
    std::size_t b = a;
    while (b + 1 < g.size() and g[b + 1] == g[b] + 1)
      ++b;
    parts.push_back(b == a ? fmt::format("{}", g[a]) : fmt::format("{}-{}", g[a], g[b]));
    a = b + 1;
  }
  return fmt::format("AHA {}", fmt::join(parts, ", "));
}

std::pair<std::vector<double>, std::vector<double>>
SegmentParameters::fields(const std::vector<double>& theta) const
{
  std::vector<double> sigma0 = _sigma0, k0 = _k0;
  for (std::size_t i = 0; i < sigma0.size(); ++i)
    if (const int j = _group_of_dof[i]; j >= 0)
    {
      sigma0[i] = theta.at(j) * kpa;
      if (_k0_follows)
        k0[i] = _k0_ratio * sigma0[i];
    }
  return {sigma0, k0};
}

std::vector<double> SegmentParameters::initial(const Config& config) const
{
  std::vector<double> theta = config.numbers("estimation.initial_kpa");
  if (theta.size() == 1)
    theta.assign(size(), theta[0]);
  if (theta.size() != size())
    throw InputError(fmt::format("estimation.initial_kpa has {} values; give one, or one per "
                                 "group ({})",
                                 theta.size(), size()));
  const double lo = config.real("estimation.lower_kpa"), hi = config.real("estimation.upper_kpa");
  if (lo > hi)
    throw InputError(fmt::format("estimation.lower_kpa ({}) is above estimation.upper_kpa ({})",
                                 lo, hi));
  for (std::size_t j = 0; j < theta.size(); ++j)
    if (theta[j] < lo or theta[j] > hi)
      throw InputError(fmt::format("estimation.initial_kpa: {} kPa (group {}) is outside the "
                                   "bounds [{}, {}] kPa",
                                   theta[j], j + 1, lo, hi));
  return theta;
}
} // namespace heart
