#pragma once
// End-diastole and end-systole of one cavity's volume curve, and the
// ejection fraction between them: what the beat, the tracked images and the
// synthetic images each report.
#include <cstddef>
#include <vector>

namespace heart
{
struct EjectionFraction
{
  double edv, esv;                ///< the curve's largest and smallest volumes
  std::size_t ed_index, es_index; ///< where in the curve they are

  /// Of a non-empty volume curve (any unit); an std::invalid_argument if empty.
  static EjectionFraction of(const std::vector<double>& volumes);

  double percent() const { return 100 * (edv - esv) / edv; }
};
} // namespace heart
