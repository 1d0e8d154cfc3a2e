#include "geometry/ejection_fraction.h"
#include <algorithm>
#include <stdexcept>

namespace heart
{
EjectionFraction EjectionFraction::of(const std::vector<double>& volumes)
{
  if (volumes.empty())
    throw std::invalid_argument("an ejection fraction needs a volume curve with one volume at least");
  const auto most = std::max_element(volumes.begin(), volumes.end()),
             least = std::min_element(volumes.begin(), volumes.end());
  return {*most, *least, std::size_t(most - volumes.begin()), std::size_t(least - volumes.begin())};
}
} // namespace heart
