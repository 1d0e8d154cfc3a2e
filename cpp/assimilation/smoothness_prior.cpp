#include "assimilation/smoothness_prior.h"
#include "geometry/aha_segments.h"

#include <cmath>
#include <map>

namespace heart
{
SmoothnessPrior::SmoothnessPrior(const std::vector<std::vector<int>>& groups, double lambda,
                                 const std::vector<double>& observed, double sigma_ref_kpa)
{
  if (lambda == 0)
    return;
  std::map<int, std::size_t> group_of;
  for (std::size_t j = 0; j < groups.size(); ++j)
    for (int s : groups[j])
      group_of[s] = j;
  for (const auto& [a, b] : aha_neighbours())
    if (group_of.count(a) and group_of.count(b) and group_of[a] != group_of[b])
      _pairs.emplace_back(group_of[a], group_of[b]);
  if (_pairs.empty())
    return;
  double yy = 0;
  for (double v : observed)
    yy += v * v;
  _weight = std::sqrt(lambda / double(_pairs.size())) * std::sqrt(yy) / sigma_ref_kpa;
}

void SmoothnessPrior::append(const std::vector<double>& theta, std::vector<double>& r,
                             std::vector<std::vector<double>>& J) const
{
  for (const auto& [a, b] : _pairs)
    r.push_back(_weight * (theta[a] - theta[b]));
  const auto rows = jacobian(J.size());
  for (std::size_t j = 0; j < J.size(); ++j)
    J[j].insert(J[j].end(), rows[j].begin(), rows[j].end());
}

std::vector<std::vector<double>> SmoothnessPrior::jacobian(std::size_t parameters) const
{
  std::vector<std::vector<double>> rows(parameters, std::vector<double>(_pairs.size(), 0.0));
  for (std::size_t k = 0; k < _pairs.size(); ++k)
  {
    rows[_pairs[k].first][k] = _weight;
    rows[_pairs[k].second][k] = -_weight;
  }
  return rows;
}
} // namespace heart
