#pragma once
// The material points of a displacement degree (forms/material_points.py):
// the quadrature points where the mechanics integrates its stress, which
// carry the fibres and the active law's state. A field there is a function
// of a Quadrature space, one value (or block) per point; the points of cell
// c are the dofs cell_dofs(c), in the rule's order.
#include <dolfinx/fem/Expression.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>
#include <span>
#include <vector>

namespace heart
{
class MaterialPoints
{
public:
  /// The points of the P1 (the centroids) or P2 (the degree-4 rule)
  /// mechanics on `mesh`.
  MaterialPoints(std::shared_ptr<dolfinx::mesh::Mesh> mesh, int degree);

  int degree() const { return _degree; }
  /// Points per cell.
  int per_cell() const { return _per_cell; }

  /// The space of fields with 1 or 3 components at the points.
  std::shared_ptr<const dolfinx::fem::FunctionSpace> space(int components) const;

  /// The dof (block) of every point of a space of the points, cell by cell:
  /// point p of cell c at c * per_cell() + p.
  std::vector<std::int32_t> point_dofs(const dolfinx::fem::FunctionSpace& Q) const;

  /// The volume (m^3) each point stands for (its weight times the cell's
  /// |det J|), in the order of point_dofs.
  const std::vector<double>& volumes() const { return _volumes; }

  /// The values of an expression compiled at these points at every point of
  /// every cell (local and ghost): value k of point i (in the order of
  /// point_dofs) at i * value_size + k.
  std::vector<double> evaluate(const dolfinx::fem::Expression<double>& e) const;

  /// Sets f from such values, with f's number of components.
  void assign(std::span<const double> values, dolfinx::fem::Function<double>& f) const;

  /// The values of f, a field of the points, in the order of evaluate.
  std::vector<double> values(const dolfinx::fem::Function<double>& f) const;

  /// Per cell the mean of such values over the cell's points, weighted by
  /// their volumes, into a DG0 function with as many components (a field for
  /// XDMF output).
  void cell_means(std::span<const double> values, dolfinx::fem::Function<double>& dg0) const;

private:
  std::shared_ptr<dolfinx::mesh::Mesh> _mesh;
  int _degree, _per_cell;
  std::size_t _cells; ///< local and ghost
  std::shared_ptr<const dolfinx::fem::FunctionSpace> _spaces[2]; ///< 1 and 3 components
  std::vector<double> _volumes;
};

/// The label of every value of `f`, a scalar field of the points: that of
/// its point's cell in `cell_labels` (tags of every local cell, in order),
/// 0 for a point of a cell without one.
std::vector<int> cell_label_of_points(const dolfinx::mesh::MeshTags<std::int32_t>& cell_labels,
                                      const dolfinx::fem::Function<double>& f);
} // namespace heart
