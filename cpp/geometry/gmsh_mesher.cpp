#include "geometry/gmsh_mesher.h"
#include "geometry/boundary_tags.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <gmsh.h>
#include <map>
#include <numeric>

namespace heart
{
namespace
{
/// gmsh is a process-wide singleton: one session per mesh.
struct GmshSession
{
  GmshSession()
  {
    gmsh::initialize();
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.NumThreads", 1); // reproducible meshes
  }
  ~GmshSession() { gmsh::finalize(); }
};

using DimTags = gmsh::vectorpair;

int add_ellipsoid(const Ellipsoid& e)
{
  const auto [cx, cy, cz] = e.centre;
  const int s = gmsh::model::occ::addSphere(cx, cy, cz, 1.0);
  gmsh::model::occ::dilate({{3, s}}, cx, cy, cz, e.semi_axes[0],
                           e.semi_axes[1], e.semi_axes[2]);
  // Turning about +x by -t takes +z to the long axis (0, sin t, cos t).
  if (e.tilt_deg != 0)
    gmsh::model::occ::rotate({{3, s}}, cx, cy, cz, 1, 0, 0, -e.tilt_deg * M_PI / 180);
  return s;
}

/// The part of `v` below the basal plane.
DimTags below_base(const DimTags& v, double base_z, double extent)
{
  const int box = gmsh::model::occ::addBox(-extent, -extent, base_z,
                                           2 * extent, 2 * extent, extent);
  DimTags out;
  std::vector<DimTags> map;
  gmsh::model::occ::cut(v, {{3, box}}, out, map);
  return out;
}

/// Tag of a boundary surface, from where its mesh nodes lie.
int classify_surface(const GenericAnatomy& g, const std::vector<double>& x,
                     double tolerance)
{
  const std::size_t n = x.size() / 3;
  double zmin = 1e300, zmax = -1e300;
  std::array<double, 4> misfit{}; // lv_endo, lv_epi, rv_endo, rv_epi
  double inside_rv = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::array<double, 3> p = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    zmin = std::min(zmin, p[2]);
    zmax = std::max(zmax, p[2]);
    misfit[0] += std::abs(g.lv_endo.rho(p) - 1);
    misfit[1] += std::abs(g.lv_epi.rho(p) - 1);
    if (g.biventricular())
    {
      misfit[2] += std::abs(g.rv_endo->rho(p) - 1);
      misfit[3] += std::abs(g.rv_epi->rho(p) - 1);
      inside_rv += g.rv_endo->rho(p) < 1;
    }
  }
  if (zmax - zmin < tolerance and std::abs(zmax - g.base_z) < tolerance)
    return tags::base;
  const int nearest = g.biventricular()
                          ? std::min_element(misfit.begin(), misfit.end())
                                - misfit.begin()
                          : (misfit[0] < misfit[1] ? 0 : 1);
  switch (nearest)
  {
  case 0:
    return tags::lv_endocardium;
  case 1: // the LV epicardium faces the RV cavity on the septum
    return inside_rv > 0.5 * n ? tags::rv_endocardium : tags::epicardium;
  case 2:
    return tags::rv_endocardium;
  default:
    return tags::epicardium;
  }
}
TetrahedralMesh mesh_with_gmsh(const GenericAnatomy& g, double size)
{
  GmshSession session;
  namespace occ = gmsh::model::occ;
  gmsh::model::add("heart");
  const double extent = 10 * g.lv_epi.semi_axes[2];
  TetrahedralMesh m;

  // Walls: LV = LV epi - LV endo; RV = RV epi - RV endo - LV epi.
  DimTags walls, out;
  std::vector<DimTags> map;
  const int lv_epi = add_ellipsoid(g.lv_epi);
  occ::cut({{3, lv_epi}}, {{3, add_ellipsoid(g.lv_endo)}}, out, map, -1, false,
           true);
  DimTags lv_wall = below_base(out, g.base_z, extent);
  DimTags rv_wall;
  if (g.biventricular())
  {
    occ::cut({{3, add_ellipsoid(*g.rv_epi)}},
             {{3, add_ellipsoid(*g.rv_endo)}, {3, lv_epi}}, out, map);
    rv_wall = below_base(out, g.base_z, extent);
  }
  else
    occ::remove({{3, lv_epi}}, true);
  walls = lv_wall;
  walls.insert(walls.end(), rv_wall.begin(), rv_wall.end());
  // Fragment makes the LV/RV interface conforming; map says who is who.
  if (g.biventricular())
    occ::fragment(walls, {}, out, map);
  else
  {
    out = walls;
    map = {walls};
  }
  occ::synchronize();
  std::map<int, int> region_of_volume;
  for (std::size_t i = 0; i < walls.size(); ++i)
    for (auto [d, t] : map[i])
      region_of_volume[t] = i < lv_wall.size() ? tags::lv_wall : tags::rv_wall;

  gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * size);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  // Delaunay gives the same mesh on every run (HXT does not), so serial and
  // parallel runs, and reruns, see one mesh.
  gmsh::option::setNumber("Mesh.Algorithm3D", 1);
  gmsh::option::setNumber("Mesh.Optimize", 1);
  // Optimise every tetrahedron whose gmsh quality is below 0.6, not only the
  // worst (default 0.3): this lifts the mean aspect ratio above the paper's.
  gmsh::option::setNumber("Mesh.OptimizeThreshold", 0.6);
  gmsh::model::mesh::generate(3);

  // Nodes, renumbered from 0.
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, param;
  gmsh::model::mesh::getNodes(node_tags, coords, param);
  std::map<std::size_t, std::int64_t> index;
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    index[node_tags[i]] = i;
  m.x = coords;

  DimTags volumes;
  gmsh::model::getEntities(volumes, 3);
  for (auto [d, t] : volumes)
  {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elements, nodes;
    gmsh::model::mesh::getElements(types, elements, nodes, 3, t);
    for (std::size_t k = 0; k < types.size(); ++k)
    {
      if (types[k] != 4) // 4-node tetrahedron
        throw std::runtime_error("gmsh produced a non-tetrahedral cell");
      for (std::size_t n : nodes[k])
        m.cells.push_back(index.at(n));
      m.region.insert(m.region.end(), elements[k].size(),
                      region_of_volume.at(t));
    }
  }

  DimTags surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (auto [d, t] : surfaces)
  {
    std::vector<int> up, down;
    gmsh::model::getAdjacencies(2, t, up, down);
    if (up.size() != 1)
      continue; // the LV/RV interface is interior
    std::vector<std::size_t> snodes;
    std::vector<double> sx, sp;
    gmsh::model::mesh::getNodes(snodes, sx, sp, 2, t, true);
    const int tag = classify_surface(g, sx, 1e-6 * extent);
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elements, nodes;
    gmsh::model::mesh::getElements(types, elements, nodes, 2, t);
    for (std::size_t k = 0; k < types.size(); ++k)
    {
      for (std::size_t n : nodes[k])
        m.facets.push_back(index.at(n));
      m.facet_tag.insert(m.facet_tag.end(), elements[k].size(), tag);
    }
  }
  return m;
}
} // namespace

TetrahedralMesh mesh_anatomy(const GenericAnatomy& g, double size)
{
  try
  {
    return mesh_with_gmsh(g, size);
  }
  catch (const std::string& e) // gmsh reports its errors as strings
  {
    throw std::runtime_error("gmsh failed: " + e);
  }
}

} // namespace heart
