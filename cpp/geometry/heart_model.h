#pragma once
// The generic anatomy as finite-element data: the distributed mesh (SI units,
// metres), its labels and its fibre field. Later stages take this plain data.
#include "geometry/generic_anatomy.h"
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>

namespace heart
{
/// Transmural layer labels (thirds of the transmural depth).
enum Layer : int { endo_layer = 1, mid_layer = 2, epi_layer = 3 };

/// What the rule-based fibres (geometry/fibres.h) are computed from, so that
/// the rule can be evaluated at any point of the mesh.
struct FibreRule
{
  /// The transmural Laplace fields (P1) and the RV free wall per cell (DG0).
  std::shared_ptr<const dolfinx::fem::Function<double>> phi_lv, phi_rv, rv_wall;
  double endo_deg, epi_deg;
  std::array<double, 3> long_axis; ///< apex to base
};

struct HeartModel
{
  std::shared_ptr<dolfinx::mesh::Mesh> mesh;
  /// Boundary facets: tags::lv_endocardium, rv_endocardium, epicardium, base.
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> boundary;
  /// Per cell: AHA segment 1-17, 18 for the RV free wall.
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> segment;
  /// Per cell: Layer.
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> layer;
  /// Per cell: AhaLevel (basal, mid, apical, apex).
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> level;
  /// Per cell (DG0): fibre, sheet and sheet-normal unit vectors, and the
  /// transmural depth (0 endocardium, 1 epicardium).
  std::shared_ptr<dolfinx::fem::Function<double>> f0, s0, n0, depth;
  /// The rule that made them; none where the fibres were given per cell.
  std::shared_ptr<const FibreRule> fibre_rule;

  /// The basal plane (m): cavities are closed there, the base moves in it.
  std::array<double, 3> base_point, base_normal;
};

/// The space of cell-wise constant fields (DG0) with `value_size` components.
std::shared_ptr<dolfinx::fem::FunctionSpace>
dg0_space(const std::shared_ptr<dolfinx::mesh::Mesh>& mesh, int value_size);

/// The polynomial degree of a Lagrange space, scalar or vector.
int lagrange_degree(const dolfinx::fem::FunctionSpace& V);

/// The space of continuous piecewise-linear vector fields (for output: XDMF
/// stores fields of the mesh's own degree).
std::shared_ptr<dolfinx::fem::FunctionSpace>
p1_vector_space(const std::shared_ptr<dolfinx::mesh::Mesh>& mesh);

/// The geometry node of each dof (block) of a P1 space of the mesh, owned
/// dofs then ghosts.
std::vector<std::int32_t> p1_dof_nodes(const dolfinx::fem::FunctionSpace& V);
/// Its inverse: the dof (block) of each geometry node of this process.
std::vector<std::int32_t> p1_node_dofs(const dolfinx::fem::FunctionSpace& V);

/// Sets model.base_point and base_normal from the facets tagged base: their
/// mean point and mean unit normal, the normal from the apex to the base.
/// Collective.
void find_base_plane(HeartModel& model);

/// Whether the boundary has facets tagged `tag` on any process (the RV
/// endocardium: whether there is an RV). Collective.
bool has_facets(const HeartModel& model, int tag);

/// Meshes the anatomy (gmsh on rank 0), distributes it over `comm`, labels
/// it and computes its fibres. `size_mm` is the target edge length.
HeartModel build_heart_model(MPI_Comm comm, const GenericAnatomy& anatomy,
                             double size_mm, double endo_deg, double epi_deg);
} // namespace heart
