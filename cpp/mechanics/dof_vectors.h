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

/// Sets the dofs of `to` (ghosts included) to `from`, of as many; an empty
/// `from` (a field a state does not carry) leaves them as they are.
inline void copy(const std::vector<double>& from, dolfinx::fem::Function<double>& to)
{
  const auto dofs = to.x()->mutable_array();
  if (!from.empty() and from.size() != dofs.size())
    throw std::logic_error("copy: " + std::to_string(from.size()) + " values for "
                           + std::to_string(dofs.size()) + " dofs");
  std::copy(from.begin(), from.end(), dofs.begin());
}

} // namespace heart
