#pragma once
// The outward unit normal of the heart's surface (the endocardia and the
// epicardium; the base is a cut, not a surface an image shows) at points on
// it: the area-weighted normals of the surface's nodes, interpolated
// linearly over the facet nearest to a point, at the facet's point nearest
// to it. Of a wall's motion, an edge in an image shows the component along
// this normal alone (the aperture problem: moved along itself, a surface
// looks the same).
#include "geometry/heart_model.h"
#include "geometry/vec3.h"

#include <dolfinx/la/Vector.h>
#include <vector>

namespace heart
{
/// The area-weighted outward normals of the nodes of each tagged surface
/// (tags 1 to 3: the LV and RV endocardia and the epicardium), as values of
/// the P1 vector space V: the surface integral of n times each node's hat
/// function, zero off the surface; ghosts updated. Collective.
std::vector<dolfinx::la::Vector<double>>
nodal_area_normals(const HeartModel& model, const std::shared_ptr<const dolfinx::fem::FunctionSpace>& V);

/// The normal at each of `points_mm`, the same on every rank. An InputError
/// naming the first point farther than `tolerance_mm` from the surface.
/// Collective.
std::vector<Vec3> surface_normals(const HeartModel& model, const std::vector<Vec3>& points_mm,
                                  double tolerance_mm);
} // namespace heart
