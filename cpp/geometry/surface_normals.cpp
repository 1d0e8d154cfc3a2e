#include "geometry/surface_normals.h"
#include "geometry/surface_triangles.h"
#include "io/all_gathered.h"
#include "io/errors.h"

#include <deformable_model.h>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/mesh/utils.h>
#include <fmt/format.h>
#include <limits>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The weights of a, b and c in the point q of triangle abc.
std::array<double, 3> barycentric(const Vec3& q, const Triangle& t)
{
  const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0], d = q - t[0];
  const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2);
  const double d1 = dot(d, e1), d2 = dot(d, e2), det = d11 * d22 - d12 * d12;
  const double v = (d22 * d1 - d12 * d2) / det, w = (d11 * d2 - d12 * d1) / det;
  return {1 - v - w, v, w};
}

/// The surface's facets (mm) with the area-weighted outward normals of
/// their nodes, every rank's on every rank.
struct NormalFacets
{
  std::vector<Triangle> triangles;
  std::vector<std::array<Vec3, 3>> normals;
};

NormalFacets normal_facets(const HeartModel& model)
{
  const auto V = p1_vector_space(model.mesh);
  const auto per_surface = nodal_area_normals(model, V);
  const mesh::Mesh& mesh = *model.mesh;
  const std::vector<std::int32_t> dof_of_node = p1_node_dofs(*V);
  std::vector<std::int32_t> facets;
  for (HeartSurface s : heart_surfaces)
    for (std::int32_t f : surface_facets(model, s))
      facets.push_back(f);
  // The nodes' normals per facet, gathered in the order of the facets'
  // triangles.
  const auto nodes = mesh::entities_to_geometry(mesh, 2, facets, false);
  std::vector<double> mine;
  for (std::int32_t node : nodes)
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t i = 3 * dof_of_node[node] + k;
      mine.push_back(per_surface[0].array()[i] + per_surface[1].array()[i]
                     + per_surface[2].array()[i]);
    }
  const std::vector<double> all = all_gathered(mine, mesh.comm());
  NormalFacets out{facet_triangles(mesh, facets), {}};
  for (std::size_t f = 0; f < all.size() / 9; ++f)
  {
    const double* a = &all[9 * f];
    out.normals.push_back({Vec3{a[0], a[1], a[2]}, Vec3{a[3], a[4], a[5]}, Vec3{a[6], a[7], a[8]}});
  }
  return out;
}
} // namespace

std::vector<la::Vector<double>>
nodal_area_normals(const HeartModel& model, const std::shared_ptr<const fem::FunctionSpace>& V)
{
  const std::map<fem::IntegralType, const mesh::MeshTags<int>*> surfaces
      = {{fem::IntegralType::exterior_facet, model.boundary.get()}};
  const ufcx_form* forms[3]
      = {form_deformable_model_normal_1, form_deformable_model_normal_2, form_deformable_model_normal_3};
  std::vector<la::Vector<double>> normals;
  for (int t = 0; t < 3; ++t)
  {
    normals.emplace_back(V->dofmap()->index_map, 3);
    fem::assemble_vector(normals[t].mutable_array(),
                         fem::create_form<double>(
                             *forms[t], {V}, std::map<std::string, std::shared_ptr<const fem::Function<double>>>{},
                             std::map<std::string, std::shared_ptr<const fem::Constant<double>>>{},
                             surfaces));
    normals[t].scatter_rev(std::plus<double>());
    normals[t].scatter_fwd();
  }
  return normals;
}

std::vector<Vec3> surface_normals(const HeartModel& model, const std::vector<Vec3>& points_mm,
                                  double tolerance_mm)
{
  const NormalFacets surface = normal_facets(model);
  std::vector<Vec3> normals;
  for (const Vec3& p : points_mm)
  {
    double nearest = std::numeric_limits<double>::max();
    std::size_t facet = 0;
    Vec3 at{};
    for (std::size_t f = 0; f < surface.triangles.size(); ++f)
    {
      const Vec3 q = closest_point(p, surface.triangles[f]);
      if (const double d = norm(p - q); d < nearest)
        nearest = d, facet = f, at = q;
    }
    if (!(nearest <= tolerance_mm))
      throw InputError(fmt::format("the point ({:.3f}, {:.3f}, {:.3f}) mm is {:.3g} mm from the "
                                   "heart's surface (the endocardia and the epicardium): a normal "
                                   "component needs a point on it, within {} mm",
                                   p[0], p[1], p[2], nearest, tolerance_mm));
    const auto w = barycentric(at, surface.triangles[facet]);
    const auto& n = surface.normals[facet];
    normals.push_back(normalised(w[0] * n[0] + w[1] * n[1] + w[2] * n[2]));
  }
  return normals;
}
} // namespace heart
