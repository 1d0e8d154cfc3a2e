#include "geometry/transmural_laplace.h"
#include "geometry/boundary_tags.h"

#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/petsc.h>
#include <laplace.h>

namespace heart
{
using namespace dolfinx;

std::pair<std::shared_ptr<fem::Function<double>>,
          std::shared_ptr<fem::Function<double>>>
transmural_fields(const mesh::MeshTags<std::int32_t>& boundary)
{
  auto mesh = std::const_pointer_cast<mesh::Mesh>(boundary.mesh());
  auto V = std::make_shared<fem::FunctionSpace>(
      fem::create_functionspace(functionspace_form_laplace_a, "phi", mesh));
  auto source = std::make_shared<fem::Function<double>>(V);
  auto a = std::make_shared<fem::Form<double>>(
      fem::create_form<double>(
          *form_laplace_a, {V, V},
          std::map<std::string, std::shared_ptr<const fem::Function<double>>>{},
          {}, {}));
  auto L = std::make_shared<fem::Form<double>>(fem::create_form<double>(
      *form_laplace_L, {V}, {{"source", source}}, {}, {}));

  const auto dofs_on = [&](int tag)
  { return fem::locate_dofs_topological(*V, 2, boundary.find(tag)); };
  const std::vector<std::int32_t> lv = dofs_on(tags::lv_endocardium),
                                  rv = dofs_on(tags::rv_endocardium),
                                  epi = dofs_on(tags::epicardium);
  std::vector<std::int32_t> fixed = lv;
  fixed.insert(fixed.end(), rv.begin(), rv.end());
  fixed.insert(fixed.end(), epi.begin(), epi.end());
  std::sort(fixed.begin(), fixed.end());
  fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());

  // Boundary values: 1 on `one`, 0 on the rest of the fixed dofs.
  const auto bc_with_one_on = [&](const std::vector<std::int32_t>& one)
  {
    auto g = std::make_shared<fem::Function<double>>(V);
    auto values = g->x()->mutable_array();
    for (std::int32_t d : one)
      values[d] = 1;
    return std::make_shared<const fem::DirichletBC<double>>(
        g, std::vector<std::int32_t>(fixed));
  };
  const auto bc_lv = bc_with_one_on(lv), bc_rv = bc_with_one_on(rv);

  // The matrix depends on the fixed dofs only, not on their values.
  la::petsc::Matrix A(fem::petsc::create_matrix(*a), false);
  fem::assemble_matrix(la::petsc::Matrix::set_block_fn(A.mat(), ADD_VALUES),
                       *a, {bc_lv});
  MatAssemblyBegin(A.mat(), MAT_FLUSH_ASSEMBLY);
  MatAssemblyEnd(A.mat(), MAT_FLUSH_ASSEMBLY);
  fem::set_diagonal<double>(la::petsc::Matrix::set_fn(A.mat(), INSERT_VALUES),
                            *V, {bc_lv});
  MatAssemblyBegin(A.mat(), MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(A.mat(), MAT_FINAL_ASSEMBLY);

  la::petsc::KrylovSolver solver(mesh->comm());
  solver.set_options_prefix("transmural_");
  la::petsc::options::set("transmural_ksp_type", "preonly");
  la::petsc::options::set("transmural_pc_type", "lu");
  la::petsc::options::set("transmural_pc_factor_mat_solver_type", "mumps");
  solver.set_from_options();
  solver.set_operator(A.mat());

  const auto solve = [&](const std::shared_ptr<const fem::DirichletBC<double>>& bc,
                         const std::string& name)
  {
    la::Vector<double> b(V->dofmap()->index_map, 1);
    fem::assemble_vector(b.mutable_array(), *L);
    fem::apply_lifting(b.mutable_array(), {a}, {{bc}}, {}, 1.0);
    b.scatter_rev(std::plus<double>());
    fem::set_bc<double>(b.mutable_array(), {bc});
    auto phi = std::make_shared<fem::Function<double>>(V);
    phi->name = name;
    la::petsc::Vector x(la::petsc::create_vector_wrap(*phi->x()), false);
    la::petsc::Vector rhs(la::petsc::create_vector_wrap(b), false);
    solver.solve(x.vec(), rhs.vec());
    phi->x()->scatter_fwd();
    return phi;
  };
  return {solve(bc_lv, "phi_lv"), solve(bc_rv, "phi_rv")};
}
} // namespace heart
