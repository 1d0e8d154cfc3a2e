#pragma once
// Where a truth beat is observed ([observation]): mesh nodes drawn at random
// (seeded) over the heart, plus some inside each group of estimation.groups
// (the paper's one node per modified region), or every node of the LV
// endocardium and the epicardium. The same points on every rank and for any
// number of ranks.
#include "geometry/heart_model.h"
#include "io/config.h"

#include <array>
#include <vector>

namespace heart
{
/// Reference positions (m), sorted within each draw. Collective.
std::vector<std::array<double, 3>> observed_nodes(const HeartModel& model, const Config& config);
} // namespace heart
