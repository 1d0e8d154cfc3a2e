#include "fitting/pull_spreading.h"
#include "io/all_gathered.h"

#include <cmath>
#include <unordered_map>

namespace heart
{
namespace
{
/// The pulls binned in cubes of side `cube` mm, so that those within a cube's
/// side of a place are in the 27 cubes around it.
class PullGrid
{
public:
  PullGrid(const std::vector<SurfacePull>& pulls, double cube) : _pulls(pulls), _cube(cube)
  {
    for (std::size_t k = 0; k < pulls.size(); ++k)
      _cells[key(cell(pulls[k].point.at))].push_back(k);
  }

  template <typename Visit>
  void for_each_near(const Vec3& at, Visit&& visit) const
  {
    const std::array<long, 3> c = cell(at);
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k)
          if (const auto found = _cells.find(key({c[0] + i, c[1] + j, c[2] + k}));
              found != _cells.end())
            for (std::size_t p : found->second)
              visit(_pulls[p]);
  }

private:
  std::array<long, 3> cell(const Vec3& x) const
  {
    return {std::lround(std::floor(x[0] / _cube)), std::lround(std::floor(x[1] / _cube)),
            std::lround(std::floor(x[2] / _cube))};
  }
  /// Cubes within 2^20 of the origin in each direction have distinct keys.
  static long key(const std::array<long, 3>& c)
  {
    constexpr long span = 1L << 21;
    return ((c[0] + span / 2) * span + (c[1] + span / 2)) * span + (c[2] + span / 2);
  }

  const std::vector<SurfacePull>& _pulls;
  double _cube;
  std::unordered_map<long, std::vector<std::size_t>> _cells;
};
} // namespace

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

  const double reach = 3 * spread_mm, s2 = 2 * spread_mm * spread_mm;
  const PullGrid grid(every, reach);
  std::vector<std::optional<Vec3>> spread;
  spread.reserve(queries.size());
  const double facing = std::cos(M_PI / 3);
  for (const SurfacePoint& q : queries)
  {
    Vec3 sum = {0, 0, 0};
    double weights = 0;
    grid.for_each_near(q.at,
                       [&](const SurfacePull& p)
                       {
                         const Vec3 r = p.point.at - q.at;
                         const double r2 = dot(r, r);
                         if (r2 > reach * reach or dot(p.point.normal, q.normal) < facing)
                           return;
                         const double w = std::exp(-r2 / s2);
                         sum = sum + w * p.pull;
                         weights += w;
                       });
    spread.push_back(weights > 0 ? std::optional<Vec3>((1 / weights) * sum) : std::nullopt);
  }
  return spread;
}
} // namespace heart
