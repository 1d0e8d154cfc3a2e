#pragma once
// Landmark points of a heart model, and field values there.
#include "geometry/heart_model.h"
#include <array>

namespace heart
{
/// The vertex of the facets tagged `tag` lowest along the long axis (the
/// base normal, which points from the apex to the base): the apex of that
/// surface. Collective; metres.
std::array<double, 3> lowest_point(const HeartModel& model, int tag);

/// The owned dof (block) of a Lagrange space at `point`, a dof point of
/// exactly one rank; -1 on the other ranks. Collective.
std::int32_t owned_dof_at(const dolfinx::fem::FunctionSpace& V, const std::array<double, 3>& point);

/// Value of a vector Lagrange field at one of its dof points (a mesh vertex
/// is one for P1 and P2). Collective.
std::array<double, 3> value_at_node(const dolfinx::fem::Function<double>& u,
                                    const std::array<double, 3>& point);
} // namespace heart
