#include "geometry/surface_triangles.h"
#include "geometry/aha_segments.h"
#include "geometry/boundary_tags.h"
#include "io/all_gathered.h"
#include "io/units.h"

#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <iterator>
#include <limits>
#include <utility>

namespace heart
{
using namespace dolfinx;

std::vector<std::int32_t> surface_facets(const HeartModel& model, HeartSurface surface)
{
  const auto& mesh = *model.mesh;
  const int tag = surface == HeartSurface::lv_endocardium   ? tags::lv_endocardium
                  : surface == HeartSurface::rv_endocardium ? tags::rv_endocardium
                                                            : tags::epicardium;
  const std::int32_t owned = mesh.topology().index_map(2)->size_local();
  const auto facet_cells = mesh.topology().connectivity(2, 3);
  std::vector<std::int32_t> facets;
  for (std::int32_t f : model.boundary->find(tag))
  {
    if (f >= owned)
      continue;
    if (tag == tags::epicardium)
    {
      const bool on_rv = model.segment->values()[facet_cells->links(f)[0]] == rv_free_wall_segment;
      if (on_rv != (surface == HeartSurface::rv_epicardium))
        continue;
    }
    facets.push_back(f);
  }
  return facets;
}

namespace
{
/// The owned geometry nodes of the facets, sorted.
std::vector<std::int32_t> owned_nodes(const mesh::Mesh& mesh, const std::vector<std::int32_t>& facets)
{
  const std::int32_t owned = mesh.geometry().index_map()->size_local();
  std::vector<std::int32_t> nodes;
  for (std::int32_t n : mesh::entities_to_geometry(mesh, 2, facets, false))
    if (n < owned)
      nodes.push_back(n);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}
} // namespace

std::vector<std::int32_t> surface_nodes(const HeartModel& model, HeartSurface surface)
{
  return owned_nodes(*model.mesh, surface_facets(model, surface));
}

std::vector<std::int32_t> base_nodes(const HeartModel& model)
{
  return owned_nodes(*model.mesh, model.boundary->find(tags::base));
}

std::vector<std::int32_t> septum_facets(const HeartModel& model)
{
  const auto& mesh = *model.mesh;
  const std::int32_t owned = mesh.topology().index_map(2)->size_local();
  const auto facet_cells = mesh.topology().connectivity(2, 3);
  std::vector<std::int32_t> facets;
  for (std::int32_t f : model.boundary->find(tags::rv_endocardium))
    if (f < owned and model.segment->values()[facet_cells->links(f)[0]] != rv_free_wall_segment)
      facets.push_back(f);
  return facets;
}

std::vector<Triangle> facet_triangles(const mesh::Mesh& mesh, const std::vector<std::int32_t>& facets)
{
  const auto nodes = mesh::entities_to_geometry(mesh, 2, facets, false);
  const auto x = mesh.geometry().x();
  std::vector<double> mine;
  for (std::size_t f = 0; f < facets.size(); ++f)
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        mine.push_back(x[3 * nodes[3 * f + v] + k] / units::mm);
  const std::vector<double> all = all_gathered(mine, mesh.comm());
  std::vector<Triangle> gathered(all.size() / 9);
  for (std::size_t t = 0; t < gathered.size(); ++t)
    for (int v = 0; v < 3; ++v)
      gathered[t][v] = {all[9 * t + 3 * v], all[9 * t + 3 * v + 1], all[9 * t + 3 * v + 2]};
  return gathered;
}

std::vector<Triangle> surface_triangles(const HeartModel& model, HeartSurface surface)
{
  return facet_triangles(*model.mesh, surface_facets(model, surface));
}

std::vector<Triangle> scored_triangles(const HeartModel& model, HeartSurface surface)
{
  std::vector<std::int32_t> facets = surface_facets(model, surface);
  if (surface == HeartSurface::lv_epicardium)
    std::ranges::copy(septum_facets(model), std::back_inserter(facets));
  return facet_triangles(*model.mesh, facets);
}

// Ericson, Real-Time Collision Detection, 5.1.5: by the Voronoi region of p.
Vec3 closest_point(const Vec3& p, const Triangle& t)
{
  const Vec3 &a = t[0], &b = t[1], &c = t[2];
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1 / (va + vb + vc);
  return a + (vb * denominator) * ab + (vc * denominator) * ac;
}

double distance_to_surface(const Vec3& x, const std::vector<Triangle>& triangles)
{
  double best = std::numeric_limits<double>::max();
  for (const Triangle& t : triangles)
    best = std::min(best, norm(x - closest_point(x, t)));
  return best;
}

std::vector<std::array<Vec3, 2>> plane_section(const std::vector<Triangle>& triangles,
                                               const Vec3& point, const Vec3& normal)
{
  std::vector<std::array<Vec3, 2>> segments;
  for (const Triangle& t : triangles)
  {
    std::array<double, 3> h;
    for (int v = 0; v < 3; ++v)
      h[v] = dot(t[v] - point, normal);
    std::vector<Vec3> cut;
    for (int v = 0; v < 3; ++v)
    {
      const int w = (v + 1) % 3;
      // From the edge's lexicographically first end: the triangles sharing
      // the edge cut it at the very same point, so the sections close.
      const auto [a, b] = t[w] < t[v] ? std::pair(w, v) : std::pair(v, w);
      if ((h[a] < 0) != (h[b] < 0))
        cut.push_back(t[a] + (h[a] / (h[a] - h[b])) * (t[b] - t[a]));
    }
    if (cut.size() == 2)
      segments.push_back({cut[0], cut[1]});
  }
  return segments;
}
} // namespace heart
