#pragma once
// Several right-hand sides through one direct solver's factorisation at
// once: MUMPS solves a block of columns for little more than the cost of one
// (the factors are read once), which is what makes the tangent of many
// parameters cheap. An iterative solver solves them one by one.
#include <dolfinx/la/Vector.h>
#include <petscksp.h>
#include <string>
#include <vector>

namespace heart
{
/// X[j] = A^-1 B[j] for every j (ghosts updated), with the LU factorisation
/// of `ksp` (a PCLU; factorised here if its operator changed) or, for any
/// other preconditioner, by its Krylov method. A ComputationError naming
/// `what` when the factorisation or a solve fails. Collective.
void solve_block(KSP ksp, const std::vector<dolfinx::la::Vector<double>>& B,
                 std::vector<dolfinx::la::Vector<double>>& X, const std::string& what);
} // namespace heart
