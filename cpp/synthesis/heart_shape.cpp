#include "synthesis/heart_shape.h"
#include "geometry/aha_segments.h"
#include "geometry/boundary_tags.h"
#include "io/errors.h"

#include <algorithm>
#include <fmt/format.h>
#include <map>

namespace heart
{
namespace
{
using Face = std::array<std::int64_t, 3>;

Face sorted(Face f)
{
  std::sort(f.begin(), f.end());
  return f;
}

/// For every boundary facet: its tetrahedron and that tetrahedron's vertex
/// off the facet (the wall's side of it).
struct FacetCell
{
  std::int64_t cell = -1, opposite = -1;
};

std::vector<FacetCell> facet_cells(const MeshMotion& motion)
{
  std::map<Face, std::size_t> index;
  for (std::size_t f = 0; f < motion.facets.size(); ++f)
    index[sorted(motion.facets[f])] = f;
  std::vector<FacetCell> found(motion.facets.size());
  for (std::size_t c = 0; c < motion.cells.size(); ++c)
    for (int off = 0; off < 4; ++off)
    {
      const auto& v = motion.cells[c];
      const Face face = sorted({v[(off + 1) % 4], v[(off + 2) % 4], v[(off + 3) % 4]});
      if (const auto f = index.find(face); f != index.end())
        found[f->second] = {static_cast<std::int64_t>(c), v[off]};
    }
  for (const FacetCell& f : found)
    if (f.cell < 0)
      throw InputError("the motion file's mesh has a boundary facet that bounds no cell");
  return found;
}

/// The triangles of `facets`, each turned to face its wall's side.
std::vector<Triangle> facing_wall(const std::vector<std::size_t>& facets, const MeshMotion& motion,
                                  const std::vector<FacetCell>& cells, const std::vector<Vec3>& x,
                                  std::vector<Face>* nodes = nullptr)
{
  std::vector<Triangle> triangles;
  for (std::size_t f : facets)
  {
    Face n = motion.facets[f];
    const Vec3 normal = cross(x[n[1]] - x[n[0]], x[n[2]] - x[n[0]]);
    if (dot(normal, x[cells[f].opposite] - x[n[0]]) < 0)
      std::swap(n[1], n[2]);
    triangles.push_back({x[n[0]], x[n[1]], x[n[2]]});
    if (nodes)
      nodes->push_back(n);
  }
  return triangles;
}

/// The endocardium's triangles (facing the wall: out of the blood) and a fan
/// over its rim, the edges used by one triangle only, each the other way.
std::vector<Triangle> closed_cavity(const std::vector<std::size_t>& facets,
                                    const MeshMotion& motion, const std::vector<FacetCell>& cells,
                                    const std::vector<Vec3>& x)
{
  std::vector<Face> nodes;
  std::vector<Triangle> surface = facing_wall(facets, motion, cells, x, &nodes);
  std::map<std::pair<std::int64_t, std::int64_t>, int> edges; // directed, as the triangles run
  for (const Face& n : nodes)
    for (int e = 0; e < 3; ++e)
      edges[{n[e], n[(e + 1) % 3]}] += 1;
  std::vector<std::pair<std::int64_t, std::int64_t>> rim;
  for (const auto& [edge, count] : edges)
    if (!edges.count({edge.second, edge.first}))
      rim.push_back(edge);
  if (rim.empty())
    return surface;
  Vec3 centre{0, 0, 0};
  for (const auto& [a, b] : rim)
    centre = centre + (1.0 / rim.size()) * x[a];
  for (const auto& [a, b] : rim)
    surface.push_back({x[b], x[a], centre});
  return surface;
}

double enclosed_volume(const std::vector<Triangle>& outward)
{
  double six = 0;
  for (const Triangle& t : outward)
    six += dot(t[0], cross(t[1], t[2]));
  return six / 6;
}
} // namespace

double HeartShape::myocardium_volume() const
{
  double v = 0;
  for (const Tetrahedron& t : cells)
    v += std::abs(signed_volume(t));
  return v;
}

double HeartShape::cavity_volume(int cavity) const
{
  // The triangles face out of the blood.
  return enclosed_volume(cavities[cavity]);
}

MeshMotion carried(const MeshMotion& motion, const AffineMap& map)
{
  MeshMotion moved = motion;
  for (Vec3& x : moved.nodes)
    x = map(x);
  for (auto& frame : moved.displacement_mm)
    for (Vec3& u : frame)
      u = map.linear(u);
  return moved;
}

HeartShape heart_shape(const MeshMotion& motion, int frame, int tagged_frame)
{
  const auto positions = [&](int f)
  {
    std::vector<Vec3> x(motion.nodes.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = motion.nodes[i] + motion.displacement_mm[f][i];
    return x;
  };
  const std::vector<Vec3> x = positions(frame), tagged = positions(tagged_frame);
  HeartShape shape;
  for (const auto& c : motion.cells)
  {
    shape.cells.push_back({x[c[0]], x[c[1]], x[c[2]], x[c[3]]});
    shape.material.push_back({tagged[c[0]], tagged[c[1]], tagged[c[2]], tagged[c[3]]});
  }
  const std::vector<FacetCell> cells = facet_cells(motion);
  std::array<std::vector<std::size_t>, 4> by_surface;
  for (std::size_t f = 0; f < motion.facets.size(); ++f)
  {
    const int tag = motion.facet_tag[f];
    const bool on_rv = motion.cell_segment[cells[f].cell] == rv_free_wall_segment;
    if (tag == tags::lv_endocardium)
      by_surface[static_cast<int>(HeartSurface::lv_endocardium)].push_back(f);
    else if (tag == tags::rv_endocardium)
      by_surface[static_cast<int>(HeartSurface::rv_endocardium)].push_back(f);
    else if (tag == tags::epicardium)
      by_surface[static_cast<int>(on_rv ? HeartSurface::rv_epicardium
                                        : HeartSurface::lv_epicardium)]
          .push_back(f);
  }
  for (HeartSurface s : heart_surfaces)
    shape.surfaces[static_cast<int>(s)]
        = facing_wall(by_surface[static_cast<int>(s)], motion, cells, x);
  shape.cavities[0] = closed_cavity(by_surface[static_cast<int>(HeartSurface::lv_endocardium)],
                                    motion, cells, x);
  shape.cavities[1] = closed_cavity(by_surface[static_cast<int>(HeartSurface::rv_endocardium)],
                                    motion, cells, x);
  return shape;
}

HeartFrame heart_frame(const MeshMotion& motion)
{
  const std::vector<Vec3>& x = motion.nodes;
  Vec3 mean{0, 0, 0};
  for (const Vec3& p : x)
    mean = mean + (1.0 / x.size()) * p;
  HeartFrame frame{};
  Vec3 normal{0, 0, 0}, point{0, 0, 0}, lv{0, 0, 0}, rv{0, 0, 0};
  int base = 0, lv_count = 0, rv_count = 0;
  for (std::size_t f = 0; f < motion.facets.size(); ++f)
  {
    const auto& n = motion.facets[f];
    const Vec3 centre = (1.0 / 3) * (x[n[0]] + x[n[1]] + x[n[2]]);
    if (motion.facet_tag[f] == tags::base)
    {
      Vec3 m = normalised(cross(x[n[1]] - x[n[0]], x[n[2]] - x[n[0]]));
      // Facets face any way: count each away from the mesh's inside.
      normal = normal + (dot(m, centre - mean) < 0 ? -1.0 : 1.0) * m;
      point = point + centre, ++base;
    }
    else if (motion.facet_tag[f] == tags::lv_endocardium)
      lv = lv + centre, ++lv_count;
    else if (motion.facet_tag[f] == tags::rv_endocardium)
      rv = rv + centre, ++rv_count;
  }
  if (base == 0 || lv_count == 0)
    throw InputError("the motion file's mesh has no base or no LV endocardium facets");
  frame.base_normal = normalised(normal);
  frame.base_point = (1.0 / base) * point;
  // The apex: the LV endocardium's node farthest below the base; the rim:
  // its nodes within 1 mm of the basal plane.
  double deepest = 0;
  Vec3 rim{0, 0, 0};
  int rim_count = 0;
  for (std::size_t f = 0; f < motion.facets.size(); ++f)
    if (motion.facet_tag[f] == tags::lv_endocardium)
      for (std::int64_t v : motion.facets[f])
      {
        const double h = dot(x[v] - frame.base_point, frame.base_normal);
        if (h < deepest)
          deepest = h, frame.apex = x[v];
        if (h > -1)
          rim = rim + x[v], ++rim_count;
      }
  frame.lv_rim_centre = rim_count > 0 ? (1.0 / rim_count) * rim : (1.0 / lv_count) * lv;
  const Vec3 to_rv = rv_count > 0 ? (1.0 / rv_count) * rv - frame.lv_rim_centre
                                  : Vec3{1, 0, 0};
  const Vec3 axis = normalised(frame.lv_rim_centre - frame.apex);
  frame.rv_direction = normalised(to_rv - dot(to_rv, axis) * axis);
  return frame;
}
} // namespace heart
