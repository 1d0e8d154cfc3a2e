#pragma once
// The 17 segments of the American Heart Association (Cerqueira et al. 2002).
//
// Levels: the apical cap (segment 17) is the myocardium beyond the tip of the
// LV cavity; from there to the base the LV is cut into equal thirds along the
// long axis (apical, mid, basal). Sectors about the long axis start at the
// anterior RV insertion (angle `anchor_deg` about z, from +x towards +y; the
// septum lies towards +x) and run clockwise seen from the base:
//   basal 1-6 and mid 7-12 in 60-degree sectors: anterior, anteroseptal,
//   inferoseptal, inferior, inferolateral, anterolateral (the two septal
//   sectors span the 120 degrees after the insertion);
//   apical 13-16 in 90-degree sectors centred on the septum: anterior,
//   septal, inferior, lateral.
#include "geometry/generic_anatomy.h"
#include <array>
#include <utility>
#include <vector>

namespace heart
{
enum AhaLevel : int { basal = 1, mid_ventricular = 2, apical = 3, apex = 4 };

constexpr int rv_free_wall_segment = 18;

/// Level of a point (mm) of the LV.
AhaLevel aha_level(const GenericAnatomy& anatomy,
                   const std::array<double, 3>& x);

/// AHA segment (1-17) of a point (mm) of the LV.
int aha_segment(const GenericAnatomy& anatomy, const std::array<double, 3>& x);

/// The pairs (a < b) of LV segments that share a border on the bull's-eye:
/// neighbours in a ring, and the segments of adjacent levels whose sectors
/// overlap (each basal with its mid segment; a mid with the one or two
/// apical ones it borders; every apical with the cap, 17). 36 pairs.
std::vector<std::pair<int, int>> aha_neighbours();
} // namespace heart
