#pragma once
// A heart model carried by an affine map (the placement of the generic heart
// in a patient's images): its nodes, its basal plane, and its fibres
// computed again by the rule on the mapped mesh.
#include "geometry/affine_map.h"
#include "geometry/heart_model.h"

namespace heart
{
/// Maps the model in place; `map` acts on millimetres. Collective.
void map_heart_model(HeartModel& model, const AffineMap& map, double endo_deg, double epi_deg);
} // namespace heart
