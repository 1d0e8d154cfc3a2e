#include "geometry/cavity_volumes.h"

#include <cavity_volume_p1.h>
#include <cavity_volume_p2.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>

namespace heart
{
using namespace dolfinx;

Volumes measure_volumes(const HeartModel& model,
                        std::shared_ptr<const fem::Function<double>> u)
{
  if (!u)
  {
    auto V = std::make_shared<fem::FunctionSpace>(fem::create_functionspace(
        functionspace_form_cavity_volume_p1_myocardium, "u", model.mesh));
    u = std::make_shared<fem::Function<double>>(V);
  }
  // Dofs per cell of the vector field: 12 for P1, 30 for P2.
  const bool p2 = u->function_space()->element()->space_dimension() == 30;
  const auto vector = [](const std::array<double, 3>& v)
  {
    return std::make_shared<const fem::Constant<double>>(
        std::vector<double>(v.begin(), v.end()));
  };
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>>
      constants = {{"base_point", vector(model.base_point)},
                   {"base_normal", vector(model.base_normal)}};
  const auto integrate = [&](const ufcx_form& form)
  {
    const auto M = fem::create_form<double>(
        form, {}, {{"u", u}}, constants,
        {{fem::IntegralType::exterior_facet, model.boundary.get()}},
        model.mesh);
    double value = fem::assemble_scalar(M);
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_SUM,
                  model.mesh->comm());
    return value;
  };
  if (p2)
    return {integrate(*form_cavity_volume_p2_lv_cavity),
            integrate(*form_cavity_volume_p2_rv_cavity),
            integrate(*form_cavity_volume_p2_myocardium)};
  return {integrate(*form_cavity_volume_p1_lv_cavity),
          integrate(*form_cavity_volume_p1_rv_cavity),
          integrate(*form_cavity_volume_p1_myocardium)};
}
} // namespace heart
