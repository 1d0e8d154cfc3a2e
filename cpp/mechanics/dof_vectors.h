#pragma once
// Moving dof arrays between plain vectors, DOLFINx functions and PETSc.
#include <dolfinx/fem/Function.h>
#include <dolfinx/la/Vector.h>
#include <dolfinx/la/petsc.h>
#include <vector>

namespace heart
{
/// A PETSc view of a DOLFINx vector (owned and ghost entries).
inline dolfinx::la::petsc::Vector wrap(dolfinx::la::Vector<double>& v)
{
  return dolfinx::la::petsc::Vector(dolfinx::la::petsc::create_vector_wrap(v), false);
}

/// Sets the dofs of `to` (ghosts included) to `from`.
inline void copy(const std::vector<double>& from, dolfinx::fem::Function<double>& to)
{
  std::copy(from.begin(), from.end(), to.x()->mutable_array().begin());
}

} // namespace heart
