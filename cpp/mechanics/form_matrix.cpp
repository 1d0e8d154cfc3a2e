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

/// Global indices of a list of local dof blocks, expanded by the block size.
std::vector<PetscInt> global_dofs(std::span<const std::int32_t> blocks, int bs,
                                  ISLocalToGlobalMapping map)
{
  std::vector<PetscInt> dofs;
  dofs.reserve(blocks.size() * bs);
  for (std::int32_t b : blocks)
    for (int k = 0; k < bs; ++k)
      dofs.push_back(PetscInt(b) * bs + k);
  ISLocalToGlobalMappingApply(map, PetscInt(dofs.size()), dofs.data(), dofs.data());
  return dofs;
}

/// Where an assembled AIJ matrix stores the entries of the rows this
/// process owns: p in the diagonal block's values, or (number of those) + p
/// in the off-diagonal block's. Holds PETSc's compressed rows while alive,
/// for one recording pass.
class StorageLayout
{
public:
  explicit StorageLayout(Mat A) : _blocks(local_blocks(A)), _diagonal(_blocks.diagonal)
  {
    MatGetOwnershipRange(A, &_row_begin, &_row_end);
    MatGetOwnershipRangeColumn(A, &_col_begin, &_col_end);
    if (_blocks.off_diagonal)
    {
      _off_diagonal.emplace(_blocks.off_diagonal);
      PetscInt count;
      MatGetLocalSize(_blocks.off_diagonal, nullptr, &count);
      _off_columns = {_blocks.off_diagonal_columns, std::size_t(count)};
    }
    // Every position of an owned entry, in either block, is 32-bit.
    const std::int64_t entries
        = std::int64_t(_diagonal.start[_diagonal.count])
          + (_off_diagonal ? std::int64_t(_off_diagonal->start[_off_diagonal->count]) : 0);
    if (entries > std::numeric_limits<std::int32_t>::max())
      throw std::length_error("FormMatrix: more entries than 32-bit positions hold");
  }

  std::int32_t diagonal_entries() const { return std::int32_t(_diagonal.start[_diagonal.count]); }

  bool owns(PetscInt row) const { return row >= _row_begin and row < _row_end; }

  /// The position of the entry (row, col), in global indices, of an owned row.
  std::int32_t position(PetscInt row, PetscInt col) const
  {
    if (col >= _col_begin and col < _col_end)
      return _diagonal.position(row - _row_begin, col - _col_begin);
    const auto at = std::ranges::lower_bound(_off_columns, col);
    if (at == _off_columns.end() or *at != col)
      throw std::logic_error("FormMatrix: an element entry outside the form's sparsity");
    return diagonal_entries() + _off_diagonal->position(row - _row_begin, at - _off_columns.begin());
  }

private:
  LocalBlocks _blocks;
  Rows _diagonal;
  std::optional<Rows> _off_diagonal;
  std::span<const PetscInt> _off_columns;
  PetscInt _row_begin, _row_end, _col_begin, _col_end;
};
} // namespace

FormMatrix::FormMatrix(std::shared_ptr<const fem::Form<double>> a)
    : _a(std::move(a)), _A(fem::petsc::create_matrix(*_a, "aij"), false)
{
}

void FormMatrix::assemble(const std::vector<std::shared_ptr<const fem::DirichletBC<double>>>& bcs)
{
  Mat A = _A.mat();
  MatZeroEntries(A);
  if (!_structured)
    fem::assemble_matrix(la::petsc::Matrix::set_block_fn(A, ADD_VALUES), *_a, bcs);
  else
  {
    std::optional<StorageLayout> layout; // made for the recording pass only
    ISLocalToGlobalMapping row_map = nullptr, col_map = nullptr;
    if (_positions.empty())
    {
      layout.emplace(A);
      _diagonal_entries = layout->diagonal_entries();
      MatGetLocalToGlobalMapping(A, &row_map, &col_map);
    }
    const int row_bs = _a->function_spaces()[0]->dofmap()->bs();
    const int col_bs = _a->function_spaces()[1]->dofmap()->bs();
    const LocalBlocks b = local_blocks(A);
    PetscScalar *diagonal, *off_diagonal = nullptr;
    MatSeqAIJGetArray(b.diagonal, &diagonal);
    if (b.off_diagonal)
      MatSeqAIJGetArray(b.off_diagonal, &off_diagonal);
    std::size_t k = 0;
    const auto add = [&](std::span<const std::int32_t> rows, std::span<const std::int32_t> cols,
                         std::span<const double> values)
    {
      if (layout)
      {
        const std::vector<PetscInt> columns = global_dofs(cols, col_bs, col_map);
        for (PetscInt row : global_dofs(rows, row_bs, row_map))
          for (PetscInt col : columns)
            if (layout->owns(row))
              _positions.push_back(layout->position(row, col));
            else
            {
              _off_process.push_back({row, col});
              _positions.push_back(-std::int32_t(_off_process.size()));
            }
      }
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
