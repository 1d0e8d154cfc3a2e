#pragma once
// The boundary surfaces of a heart model as triangles (mm), gathered on
// every rank (distances to contour points, sections by image planes), and
// their facets and nodes.
#include "geometry/heart_model.h"
#include "geometry/heart_surfaces.h"
#include "geometry/vec3.h"
#include <vector>

namespace heart
{
using Triangle = std::array<Vec3, 3>;

/// The owned facets of `surface`.
std::vector<std::int32_t> surface_facets(const HeartModel& model, HeartSurface surface);

/// The owned geometry nodes of `surface`, sorted.
std::vector<std::int32_t> surface_nodes(const HeartModel& model, HeartSurface surface);

/// The owned geometry nodes of the base, sorted.
std::vector<std::int32_t> base_nodes(const HeartModel& model);

/// The owned facets of the RV endocardium on the septum (their cells in the
/// LV wall): the LV wall's outer boundary there.
std::vector<std::int32_t> septum_facets(const HeartModel& model);

/// The facets in mm, every rank's on every rank, in rank order. Collective.
std::vector<Triangle> facet_triangles(const dolfinx::mesh::Mesh& mesh,
                                      const std::vector<std::int32_t>& facets);

/// The facets of `surface` in mm. Collective.
std::vector<Triangle> surface_triangles(const HeartModel& model, HeartSurface surface);

/// The facets (mm) a reference contour of `surface` is measured against: the
/// surface, and for the LV epicardium the septum's RV side too. An analyst's
/// LV epicardial contour is the LV wall's outer boundary, which along the
/// septum is the RV endocardium (the shared examination's 4-chamber view
/// draws it there, and its short-axis contours near the base). Collective.
std::vector<Triangle> scored_triangles(const HeartModel& model, HeartSurface surface);

/// The point of the triangle nearest to p.
Vec3 closest_point(const Vec3& p, const Triangle& t);

/// The distance (mm) from x to the nearest of the triangles.
double distance_to_surface(const Vec3& x, const std::vector<Triangle>& triangles);

/// The segments in which the plane (point, unit normal) cuts the triangles.
/// Triangles sharing an edge cut it at the same point: the section of a
/// closed surface is a set of closed polygons.
std::vector<std::array<Vec3, 2>> plane_section(const std::vector<Triangle>& triangles,
                                               const Vec3& point, const Vec3& normal);
} // namespace heart
