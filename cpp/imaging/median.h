#pragma once
// The median of a sample: a robust centre of per-slice or per-ray figures.
#include <algorithm>
#include <vector>

namespace heart
{
/// The median (the upper one of an even count) of a non-empty sample.
inline double median(std::vector<double> values)
{
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}
} // namespace heart
