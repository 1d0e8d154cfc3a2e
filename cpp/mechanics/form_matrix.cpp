#include "mechanics/form_matrix.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <algorithm>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>

namespace heart
{
using namespace dolfinx;

namespace
{
/// An AIJ matrix's local rows as PETSc stores them: the block of the
/// columns this process owns and, in parallel, that of the others'
/// columns, which PETSc numbers by `off_diagonal_columns` (their global
/// indices, ascending).
struct LocalBlocks
{
  Mat diagonal, off_diagonal = nullptr;
  const PetscInt* off_diagonal_columns = nullptr;
};

LocalBlocks local_blocks(Mat A)
{
  PetscBool distributed;
  PetscObjectTypeCompare(reinterpret_cast<PetscObject>(A), MATMPIAIJ, &distributed);
  if (!distributed)
    return {A};
  LocalBlocks b;
  MatMPIAIJGetSeqAIJ(A, &b.diagonal, &b.off_diagonal, &b.off_diagonal_columns);
  return b;
}

/// The compressed rows of a sequential AIJ matrix (PETSc's own arrays).
struct Rows
{
  const PetscInt *start = nullptr, *column = nullptr;
  PetscInt count = 0;

  explicit Rows(Mat M) : _M(M)
  {
    PetscBool done;
    MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &count, &start, &column, &done);
    if (!done)
      throw std::logic_error("FormMatrix: PETSc gave no compressed rows");
  }
  ~Rows()
  {
    PetscBool done;
    MatRestoreRowIJ(_M, 0, PETSC_FALSE, PETSC_FALSE, &count, &start, &column, &done);
  }
  Rows(const Rows&) = delete;
  Rows& operator=(const Rows&) = delete;

  /// Where (row, col) is stored in the matrix's values.
  std::int32_t position(PetscInt row, PetscInt col) const
  {
    const PetscInt* first = column + start[row];
    const PetscInt* last = column + start[row + 1];
    const PetscInt* at = std::lower_bound(first, last, col);
    if (at == last or *at != col)
      throw std::logic_error("FormMatrix: an element entry outside the form's sparsity");
    return std::int32_t(at - column);
  }

private:
  Mat _M;
};

/// Local dof indices of a list of dof blocks, expanded by the block size.
std::vector<PetscInt> unblocked(std::span<const std::int32_t> blocks, int bs)
{
  std::vector<PetscInt> dofs;
  dofs.reserve(blocks.size() * bs);
  for (std::int32_t b : blocks)
    for (int k = 0; k < bs; ++k)
      dofs.push_back(PetscInt(b) * bs + k);
  return dofs;
}
} // namespace

FormMatrix::FormMatrix(std::shared_ptr<const fem::Form<double>> a)
    : _a(std::move(a)), _A(fem::petsc::create_matrix(*_a, "aij"), false)
{
}

void FormMatrix::record(std::span<const std::int32_t> rows, std::span<const std::int32_t> cols)
{
  Mat A = _A.mat();
  ISLocalToGlobalMapping row_map, col_map;
  MatGetLocalToGlobalMapping(A, &row_map, &col_map);
  std::vector<PetscInt> r = unblocked(rows, _a->function_spaces()[0]->dofmap()->bs());
  std::vector<PetscInt> c = unblocked(cols, _a->function_spaces()[1]->dofmap()->bs());
  ISLocalToGlobalMappingApply(row_map, PetscInt(r.size()), r.data(), r.data());
  ISLocalToGlobalMappingApply(col_map, PetscInt(c.size()), c.data(), c.data());
  PetscInt row_begin, row_end, col_begin, col_end;
  MatGetOwnershipRange(A, &row_begin, &row_end);
  MatGetOwnershipRangeColumn(A, &col_begin, &col_end);

  const LocalBlocks b = local_blocks(A);
  const Rows diagonal(b.diagonal);
  _diagonal_entries = std::int32_t(diagonal.start[diagonal.count]);
  std::optional<Rows> off_diagonal;
  if (b.off_diagonal)
    off_diagonal.emplace(b.off_diagonal);
  PetscInt off_count = 0;
  if (b.off_diagonal)
    MatGetLocalSize(b.off_diagonal, nullptr, &off_count);
  const PetscInt* off_columns_end = b.off_diagonal_columns + off_count;
  for (PetscInt row : r)
    for (PetscInt col : c)
    {
      if (row < row_begin or row >= row_end)
      {
        _off_process.push_back({row, col});
        _positions.push_back(-std::int32_t(_off_process.size()));
      }
      else if (col >= col_begin and col < col_end)
        _positions.push_back(diagonal.position(row - row_begin, col - col_begin));
      else
      {
        const PetscInt* at = std::lower_bound(b.off_diagonal_columns, off_columns_end, col);
        if (at == off_columns_end or *at != col)
          throw std::logic_error("FormMatrix: an element entry outside the form's sparsity");
        const std::int64_t p = std::int64_t(_diagonal_entries)
                               + off_diagonal->position(row - row_begin, at - b.off_diagonal_columns);
        if (p > std::numeric_limits<std::int32_t>::max())
          throw std::length_error("FormMatrix: more entries than 32-bit positions hold");
        _positions.push_back(std::int32_t(p));
      }
    }
}

void FormMatrix::assemble(const std::vector<std::shared_ptr<const fem::DirichletBC<double>>>& bcs)
{
  Mat A = _A.mat();
  MatZeroEntries(A);
  if (!_structured)
    fem::assemble_matrix(la::petsc::Matrix::set_block_fn(A, ADD_VALUES), *_a, bcs);
  else
  {
    const bool recording = _positions.empty();
    const LocalBlocks b = local_blocks(A);
    PetscScalar *diagonal, *off_diagonal = nullptr;
    MatSeqAIJGetArray(b.diagonal, &diagonal);
    if (b.off_diagonal)
      MatSeqAIJGetArray(b.off_diagonal, &off_diagonal);
    std::size_t k = 0;
    const auto add = [&](std::span<const std::int32_t> rows, std::span<const std::int32_t> cols,
                         std::span<const double> values)
    {
      if (recording)
        record(rows, cols);
      if (k + values.size() > _positions.size())
        throw std::logic_error("FormMatrix: the form's cells came in another order");
      for (double v : values)
      {
        const std::int32_t p = _positions[k++];
        if (p >= _diagonal_entries)
          off_diagonal[p - _diagonal_entries] += v;
        else if (p >= 0)
          diagonal[p] += v;
        else
        {
          const auto& [row, col] = _off_process[-1 - p];
          MatSetValue(A, row, col, v, ADD_VALUES);
        }
      }
      return 0;
    };
    fem::assemble_matrix(add, *_a, bcs);
    MatSeqAIJRestoreArray(b.diagonal, &diagonal);
    if (b.off_diagonal)
      MatSeqAIJRestoreArray(b.off_diagonal, &off_diagonal);
    if (k != _positions.size())
      throw std::logic_error("FormMatrix: the form's cells came in another order");
  }
  if (!bcs.empty())
  {
    // Rows of the conditions: 1 on the diagonal, inserted after the sums.
    MatAssemblyBegin(A, MAT_FLUSH_ASSEMBLY);
    MatAssemblyEnd(A, MAT_FLUSH_ASSEMBLY);
    fem::set_diagonal<double>(la::petsc::Matrix::set_fn(A, INSERT_VALUES),
                              *_a->function_spaces()[0], bcs);
  }
  MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
  _structured = true;
}
} // namespace heart
