#pragma once
// The matrix of a bilinear form that is assembled again and again (the
// Jacobian of every Newton step, the tangent's derivatives of every time
// step), with the same sparsity every time.
//
// A form's cells hand their element matrices to the assembler in the same
// order at every assembly. After the first assembly has fixed PETSc's
// sparsity, the second records where each element entry lands in PETSc's
// arrays, and every later one adds it there directly. MatSetValues searches
// a row for every entry; on the stabilised P1/P1 formulation, whose
// unknowns come in no blocks, that search was a fifth of an estimation's
// time. Entries of rows another process owns still go through MatSetValues
// (PETSc sends them on at the end of the assembly).
#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/Form.h>
#include <dolfinx/la/petsc.h>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace heart
{
class FormMatrix
{
public:
  /// An AIJ matrix with the sparsity of `a`.
  explicit FormMatrix(std::shared_ptr<const dolfinx::fem::Form<double>> a);

  /// Assembles the form at its coefficients' current values, with the rows
  /// and columns of the dofs of `bcs` zeroed and 1 on their diagonal (the
  /// form is then square). Collective.
  void assemble(const std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<double>>>& bcs = {});

  Mat mat() const { return _A.mat(); }

private:
  std::shared_ptr<const dolfinx::fem::Form<double>> _a;
  dolfinx::la::petsc::Matrix _A;
  bool _structured = false; ///< PETSc's sparsity is final (after one assembly)
  /// Per element entry, in the assembler's order: p in the local diagonal
  /// block's values, (number of those) + p in the off-diagonal block's, or
  /// -1 - k for the k-th entry of a row another process owns.
  std::vector<std::int32_t> _positions;
  std::int32_t _diagonal_entries = 0;
  /// (global row, global column) of the entries of rows another process owns.
  std::vector<std::array<PetscInt, 2>> _off_process;
};
} // namespace heart
