#include "geometry/material_points.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>
#include <numeric>

namespace heart
{
using namespace dolfinx;

namespace
{
int slot(int components)
{
  switch (components)
  {
  case 1: return 0;
  case 3: return 1;
  }
  throw std::logic_error("no space of the material points with " + std::to_string(components)
                         + " components");
}
} // namespace

MaterialPoints::MaterialPoints(std::shared_ptr<mesh::Mesh> mesh, int degree)
    : _mesh(std::move(mesh)), _degree(degree)
{
  if (degree != 1 and degree != 2)
    throw std::logic_error("no material points for displacement degree " + std::to_string(degree));
  // The mechanics forms' own fields of the points: sigma_0 and the fibres.
  const auto space = [&](const char* name)
  {
    return std::make_shared<const fem::FunctionSpace>(fem::create_functionspace(
        degree == 1 ? functionspace_form_mechanics_p1_Rdyn_mooney_rivlin
                    : functionspace_form_mechanics_p2_Rdyn_mooney_rivlin,
        name, _mesh));
  };
  _spaces[0] = space("sigma0");
  _spaces[1] = space("f0");
  const auto cell_map = _mesh->topology().index_map(3);
  _cells = cell_map->size_local() + cell_map->num_ghosts();
  _per_cell = _spaces[0]->dofmap()->cell_dofs(0).size();

  // Each point's volume: the rule's integral of its test function.
  const fem::Form<double> a = fem::create_form<double>(
      degree == 1 ? *form_mechanics_p1_point_volumes : *form_mechanics_p2_point_volumes,
      {_spaces[1]}, std::map<std::string, std::shared_ptr<const fem::Function<double>>>{},
      std::map<std::string, std::shared_ptr<const fem::Constant<double>>>{}, {});
  la::Vector<double> b(_spaces[1]->dofmap()->index_map, 3);
  fem::assemble_vector(b.mutable_array(), a);
  b.scatter_rev(std::plus<double>());
  b.scatter_fwd();
  const auto blocks = point_dofs(*_spaces[1]);
  _volumes.resize(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i)
    _volumes[i] = b.array()[3 * blocks[i]];
}

std::shared_ptr<const fem::FunctionSpace> MaterialPoints::space(int components) const
{
  return _spaces[slot(components)];
}

std::vector<std::int32_t> MaterialPoints::point_dofs(const fem::FunctionSpace& Q) const
{
  std::vector<std::int32_t> dofs(_cells * _per_cell);
  for (std::size_t c = 0; c < _cells; ++c)
  {
    const auto cell = Q.dofmap()->cell_dofs(c);
    if (cell.size() != std::size_t(_per_cell))
      throw std::logic_error("a space that is not of the material points");
    std::copy(cell.begin(), cell.end(), dofs.begin() + c * _per_cell);
  }
  return dofs;
}

std::vector<double> MaterialPoints::evaluate(const fem::Expression<double>& e) const
{
  if (e.X().second[0] != std::size_t(_per_cell))
    throw std::logic_error("an expression not compiled at the material points");
  std::vector<std::int32_t> cells(_cells);
  std::iota(cells.begin(), cells.end(), 0);
  // Per cell, the values are point-major.
  const std::size_t row = _per_cell * e.value_size();
  std::vector<double> values(_cells * row);
  struct Rows
  {
    double* data;
    std::size_t row;
    double& operator()(std::size_t c, std::size_t j) { return data[c * row + j]; }
  } rows{values.data(), row};
  e.eval(cells, rows);
  return values;
}

void MaterialPoints::assign(std::span<const double> values, fem::Function<double>& f) const
{
  const int bs = f.function_space()->dofmap()->bs();
  const auto dofs = point_dofs(*f.function_space());
  if (values.size() != dofs.size() * bs)
    throw std::logic_error("values that are not those of a field of the material points");
  auto x = f.x()->mutable_array();
  for (std::size_t i = 0; i < dofs.size(); ++i)
    for (int k = 0; k < bs; ++k)
      x[bs * dofs[i] + k] = values[i * bs + k];
}

std::vector<double> MaterialPoints::values(const fem::Function<double>& f) const
{
  const int bs = f.function_space()->dofmap()->bs();
  const auto dofs = point_dofs(*f.function_space());
  const auto x = f.x()->array();
  std::vector<double> v(dofs.size() * bs);
  for (std::size_t i = 0; i < dofs.size(); ++i)
    for (int k = 0; k < bs; ++k)
      v[i * bs + k] = x[bs * dofs[i] + k];
  return v;
}

void MaterialPoints::cell_means(std::span<const double> values, fem::Function<double>& dg0) const
{
  const int bs = dg0.function_space()->dofmap()->bs();
  if (values.size() != _volumes.size() * bs)
    throw std::logic_error("values that are not those of the material points");
  auto y = dg0.x()->mutable_array();
  const auto& dofmap = *dg0.function_space()->dofmap();
  for (std::size_t c = 0; c < _cells; ++c)
  {
    const std::int32_t to = dofmap.cell_dofs(c)[0];
    double volume = 0;
    for (int p = 0; p < _per_cell; ++p)
      volume += _volumes[c * _per_cell + p];
    for (int k = 0; k < bs; ++k)
    {
      double sum = 0;
      for (int p = 0; p < _per_cell; ++p)
      {
        const std::size_t i = c * _per_cell + p;
        sum += _volumes[i] * values[i * bs + k];
      }
      y[bs * to + k] = sum / volume;
    }
  }
}

std::vector<int> cell_label_of_points(const mesh::MeshTags<std::int32_t>& cell_labels,
                                      const fem::Function<double>& f)
{
  const auto labels = cell_labels.values();
  const auto& dofmap = *f.function_space()->dofmap();
  std::vector<int> of_points(f.x()->array().size(), 0);
  for (std::size_t c = 0; c < labels.size(); ++c)
    for (std::int32_t point : dofmap.cell_dofs(c))
      of_points[point] = labels[c];
  return of_points;
}
} // namespace heart
