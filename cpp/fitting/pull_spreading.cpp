#include "fitting/pull_spreading.h"
#include "io/all_gathered.h"

#include <cmath>

namespace heart
{
namespace
{
/// Cubes within 2^20 of the origin in each direction have distinct keys.
long key(const std::array<long, 3>& c)
{
  constexpr long span = 1L << 21;
  return ((c[0] + span / 2) * span + (c[1] + span / 2)) * span + (c[2] + span / 2);
}
} // namespace

GaussianMean::GaussianMean(std::vector<SurfacePull> pulls, double spread_mm)
    : _pulls(std::move(pulls)), _reach(3 * spread_mm), _two_variances(2 * spread_mm * spread_mm)
{
  for (std::size_t k = 0; k < _pulls.size(); ++k)
    _cubes[key(cube(_pulls[k].point.at))].push_back(k);
}

std::array<long, 3> GaussianMean::cube(const Vec3& x) const
{
  return {std::lround(std::floor(x[0] / _reach)), std::lround(std::floor(x[1] / _reach)),
          std::lround(std::floor(x[2] / _reach))};
}

template <typename Admit>
std::optional<Vec3> GaussianMean::mean(const Vec3& at, Admit&& admit) const
{
  Vec3 sum = {0, 0, 0};
  double weights = 0;
  const std::array<long, 3> c = cube(at);
  for (long i = -1; i <= 1; ++i)
    for (long j = -1; j <= 1; ++j)
      for (long k = -1; k <= 1; ++k)
      {
        const auto found = _cubes.find(key({c[0] + i, c[1] + j, c[2] + k}));
        if (found == _cubes.end())
          continue;
        for (std::size_t index : found->second)
        {
          const SurfacePull& p = _pulls[index];
          const Vec3 r = p.point.at - at;
          const double r2 = dot(r, r);
          if (r2 > _reach * _reach or !admit(p))
            continue;
          const double w = std::exp(-r2 / _two_variances);
          sum = sum + w * p.pull;
          weights += w;
        }
      }
  return weights > 0 ? std::optional<Vec3>((1 / weights) * sum) : std::nullopt;
}

std::optional<Vec3> GaussianMean::at(const Vec3& at) const
{
  return mean(at, [](const SurfacePull&) { return true; });
}

std::optional<Vec3> GaussianMean::facing(const SurfacePoint& q) const
{
  const double cos_60 = 0.5;
  return mean(q.at, [&](const SurfacePull& p) { return dot(p.point.normal, q.normal) >= cos_60; });
}

std::vector<std::optional<Vec3>> spread_pulls(const std::vector<SurfacePull>& pulls,
                                              const std::vector<SurfacePoint>& queries,
                                              double spread_mm, MPI_Comm comm)
{
  // Plain doubles across ranks: the place, the normal and the pull.
  std::vector<double> mine;
  for (const SurfacePull& p : pulls)
    for (const Vec3* v : {&p.point.at, &p.point.normal, &p.pull})
      mine.insert(mine.end(), v->begin(), v->end());
  const std::vector<double> all = all_gathered(mine, comm);
  std::vector<SurfacePull> every;
  for (const double* v = all.data(); v < all.data() + all.size(); v += 9)
    every.push_back({{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}}, {v[6], v[7], v[8]}});

  const GaussianMean mean(std::move(every), spread_mm);
  std::vector<std::optional<Vec3>> spread;
  spread.reserve(queries.size());
  for (const SurfacePoint& q : queries)
    spread.push_back(mean.facing(q));
  return spread;
}
} // namespace heart
