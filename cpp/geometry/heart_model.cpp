#include "geometry/heart_model.h"
#include "io/errors.h"
#include "io/units.h"
#include "geometry/aha_segments.h"
#include "geometry/boundary_tags.h"
#include "geometry/gmsh_mesher.h"
#include "geometry/fibres.h"

#include <basix/finite-element.h>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/io/cells.h>
#include <dolfinx/io/xdmf_utils.h>
#include <dolfinx/mesh/cell_types.h>
#include <dolfinx/mesh/utils.h>
#include <numeric>

namespace heart
{
using namespace dolfinx;

namespace
{
using units::mm;

std::shared_ptr<mesh::Mesh> distribute(MPI_Comm comm, const TetrahedralMesh& m)
{
  // Rank 0 holds every cell; create_mesh partitions and distributes them.
  const auto perm = io::cells::perm_gmsh(mesh::CellType::tetrahedron, 4);
  std::vector<std::int64_t> cells(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size() / 4; ++c)
    for (int i = 0; i < 4; ++i)
      cells[4 * c + i] = m.cells[4 * c + perm[i]];
  std::vector<std::int32_t> offsets(m.cells.size() / 4 + 1);
  for (std::size_t c = 0; c < offsets.size(); ++c)
    offsets[c] = 4 * c;
  std::vector<double> x(m.x.size());
  std::transform(m.x.begin(), m.x.end(), x.begin(),
                 [](double v) { return v * mm; });
  fem::CoordinateElement element(mesh::CellType::tetrahedron, 1);
  return std::make_shared<mesh::Mesh>(mesh::create_mesh(
      comm, graph::AdjacencyList<std::int64_t>(cells, offsets), element, x,
      {x.size() / 3, 3}, mesh::GhostMode::shared_facet));
}

/// Tags entities of dimension `dim` given by input node indices.
std::shared_ptr<mesh::MeshTags<std::int32_t>>
transfer_tags(const std::shared_ptr<mesh::Mesh>& mesh, int dim,
              const std::vector<std::int64_t>& entities,
              const std::vector<std::int32_t>& values)
{
  mesh->topology_mutable().create_connectivity(dim, 0);
  mesh->topology_mutable().create_connectivity(dim, mesh->topology().dim());
  auto [local, local_values]
      = io::xdmf_utils::distribute_entity_data(*mesh, dim, entities, values);
  const int n = dim + 1; // vertices of a simplex
  std::vector<std::int32_t> offsets(local_values.size() + 1);
  for (std::size_t i = 0; i < offsets.size(); ++i)
    offsets[i] = n * i;
  return std::make_shared<mesh::MeshTags<std::int32_t>>(
      mesh::create_meshtags<std::int32_t>(
          mesh, dim, graph::AdjacencyList<std::int32_t>(local, offsets),
          std::span<const std::int32_t>(local_values)));
}

/// The mean of the owned mesh nodes: a point on the apex side of the base.
std::array<double, 3> mean_node(const mesh::Mesh& mesh)
{
  const std::int32_t owned = mesh.geometry().index_map()->size_local();
  const auto x = mesh.geometry().x();
  double sum[4] = {0, 0, 0, double(owned)};
  for (std::int32_t i = 0; i < owned; ++i)
    for (int k = 0; k < 3; ++k)
      sum[k] += x[3 * i + k];
  MPI_Allreduce(MPI_IN_PLACE, sum, 4, MPI_DOUBLE, MPI_SUM, mesh.comm());
  return {sum[0] / sum[3], sum[1] / sum[3], sum[2] / sum[3]};
}

} // namespace

bool has_facets(const HeartModel& model, int tag)
{
  int local = !model.boundary->find(tag).empty(), any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, model.mesh->comm());
  return any;
}

void find_base_plane(HeartModel& model)
{
  const auto& mesh = *model.mesh;
  const std::vector<std::int32_t> base = model.boundary->find(tags::base);
  const std::int32_t owned = mesh.topology().index_map(2)->size_local();
  const auto nodes = mesh::entities_to_geometry(mesh, 2, base, false);
  const auto x = mesh.geometry().x();
  const std::array<double, 3> inside = mean_node(mesh);
  double sum[7] = {0, 0, 0, 0, 0, 0, 0}; // point, normal, count
  for (std::size_t f = 0; f < base.size(); ++f)
  {
    if (base[f] >= owned)
      continue;
    const double* p[3] = {&x[3 * nodes[3 * f]], &x[3 * nodes[3 * f + 1]], &x[3 * nodes[3 * f + 2]]};
    const double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    // Facet orientations are arbitrary: count each with its normal away from
    // the mesh's inside.
    double centre[3], away = 0;
    for (int k = 0; k < 3; ++k)
    {
      centre[k] = (p[0][k] + p[1][k] + p[2][k]) / 3;
      away += n[k] * (centre[k] - inside[k]);
    }
    const double sign = away < 0 ? -1 : 1;
    for (int k = 0; k < 3; ++k)
    {
      sum[k] += centre[k];
      sum[3 + k] += sign * n[k] / len;
    }
    sum[6] += 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, sum, 7, MPI_DOUBLE, MPI_SUM, mesh.comm());
  if (sum[6] == 0)
    throw InputError("the mesh has no facets tagged base");
  const double len = std::sqrt(sum[3] * sum[3] + sum[4] * sum[4] + sum[5] * sum[5]);
  model.base_point = {sum[0] / sum[6], sum[1] / sum[6], sum[2] / sum[6]};
  model.base_normal = {sum[3] / len, sum[4] / len, sum[5] / len};
}

std::vector<std::int32_t> p1_dof_nodes(const fem::FunctionSpace& V)
{
  const auto& mesh = *V.mesh();
  const auto& map = *V.dofmap()->index_map;
  std::vector<std::int32_t> nodes(map.size_local() + map.num_ghosts(), -1);
  const auto& geometry_dofs = mesh.geometry().dofmap();
  const std::int32_t cells
      = mesh.topology().index_map(3)->size_local() + mesh.topology().index_map(3)->num_ghosts();
  // P1 dofs and geometry nodes follow the same reference vertex order.
  for (std::int32_t c = 0; c < cells; ++c)
  {
    const auto cell_nodes = geometry_dofs.links(c);
    const auto dofs = V.dofmap()->cell_dofs(c);
    for (std::size_t k = 0; k < dofs.size(); ++k)
      nodes[dofs[k]] = cell_nodes[k];
  }
  return nodes;
}

std::vector<std::int32_t> p1_node_dofs(const fem::FunctionSpace& V)
{
  const std::vector<std::int32_t> node_of_dof = p1_dof_nodes(V);
  std::vector<std::int32_t> dof_of_node(V.mesh()->geometry().x().size() / 3, -1);
  for (std::size_t d = 0; d < node_of_dof.size(); ++d)
    dof_of_node[node_of_dof[d]] = static_cast<std::int32_t>(d);
  return dof_of_node;
}

int lagrange_degree(const fem::FunctionSpace& V)
{
  const fem::FiniteElement& e = *V.element();
  return (e.num_sub_elements() > 0 ? *e.sub_elements().front() : e).basix_element().degree();
}

std::shared_ptr<fem::FunctionSpace> dg0_space(const std::shared_ptr<mesh::Mesh>& mesh,
                                              int value_size)
{
  const auto element = basix::create_element(
      basix::element::family::P, basix::cell::type::tetrahedron, 0,
      basix::element::lagrange_variant::equispaced, true);
  return std::make_shared<fem::FunctionSpace>(
      fem::create_functionspace(mesh, element, value_size));
}

std::shared_ptr<fem::FunctionSpace> p1_vector_space(const std::shared_ptr<mesh::Mesh>& mesh)
{
  const auto element = basix::create_element(basix::element::family::P,
                                             basix::cell::type::tetrahedron, 1,
                                             basix::element::lagrange_variant::equispaced, false);
  return std::make_shared<fem::FunctionSpace>(fem::create_functionspace(mesh, element, 3));
}

HeartModel build_heart_model(MPI_Comm comm, const GenericAnatomy& anatomy,
                             double size_mm, double endo_deg, double epi_deg)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  TetrahedralMesh tm;
  if (rank == 0)
    tm = mesh_anatomy(anatomy, size_mm);

  HeartModel model;
  auto mesh = distribute(comm, tm);
  model.mesh = mesh;
  model.base_point = {0, 0, anatomy.base_z * mm};
  model.base_normal = {0, 0, 1};
  const int tdim = 3;
  model.boundary = transfer_tags(mesh, tdim - 1, tm.facets, tm.facet_tag);
  const auto region = transfer_tags(mesh, tdim, tm.cells, tm.region);

  // Cell labels: RV free wall from the mesher; fibres from the boundary tags;
  // layer from the depth, AHA segment and level from position.
  const auto cell_map = mesh->topology().index_map(tdim);
  const std::int32_t num_cells = cell_map->size_local() + cell_map->num_ghosts();
  std::vector<std::int32_t> in_rv(num_cells, 0);
  for (std::size_t i = 0; i < region->indices().size(); ++i)
    in_rv[region->indices()[i]] = region->values()[i] == tags::rv_wall;
  compute_fibres(model, in_rv, endo_deg, epi_deg);

  std::vector<std::int32_t> cells(num_cells);
  std::iota(cells.begin(), cells.end(), 0);
  const std::vector<double> centroid = mesh::compute_midpoints(*mesh, tdim, cells);
  std::vector<std::int32_t> segment(num_cells), layer(num_cells),
      level(num_cells);
  const auto depth = model.depth->x()->array();
  for (std::int32_t k = 0; k < num_cells; ++k)
  {
    const std::array<double, 3> p = {centroid[3 * k] / mm,
                                     centroid[3 * k + 1] / mm,
                                     centroid[3 * k + 2] / mm};
    segment[k] = in_rv[k] ? rv_free_wall_segment : aha_segment(anatomy, p);
    level[k] = aha_level(anatomy, p);
    layer[k] = transmural_layer(depth[model.depth->function_space()->dofmap()->cell_dofs(k)[0]]);
  }
  const auto cell_tags = [&](std::vector<std::int32_t>& v)
  {
    return std::make_shared<mesh::MeshTags<std::int32_t>>(
        mesh, tdim, std::vector<std::int32_t>(cells), std::move(v));
  };
  model.segment = cell_tags(segment);
  model.layer = cell_tags(layer);
  model.level = cell_tags(level);
  model.segment->name = "segment";
  model.layer->name = "layer";
  model.level->name = "level";
  model.boundary->name = "boundary";
  return model;
}
} // namespace heart
