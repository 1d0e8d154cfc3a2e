#pragma once
// The observation operator of displacements: the value of the displacement
// field at points of the reference configuration. Linear in the field, so
// the same operator observes a tangent.
#include "geometry/heart_model.h"

#include <array>
#include <dolfinx/fem/FunctionSpace.h>
#include <vector>

namespace heart
{
class PointObservation
{
public:
  /// Points in the reference configuration (m). An InputError naming the
  /// first point that no cell of the heart contains. Collective.
  PointObservation(const HeartModel& model, std::shared_ptr<const dolfinx::fem::FunctionSpace> V,
                   const std::vector<std::array<double, 3>>& points);

  /// The displacement (3 values per point, in the points' order) of the
  /// field with dofs `u` (ghosts included), the same on every rank. Collective.
  std::vector<double> operator()(const std::vector<double>& u) const;

private:
  MPI_Comm _comm;
  std::size_t _points;
  /// For each point this rank evaluates: its index, then the block dofs of
  /// its cell and the basis functions' values there.
  struct Stencil
  {
    std::size_t point;
    std::vector<std::int32_t> dofs;
    std::vector<double> weights;
  };
  std::vector<Stencil> _stencils;
};
} // namespace heart
