#include "geometry/cavity_volumes.h"

#include <cavity_volume_p1.h>
#include <cavity_volume_p2.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>

namespace heart
{
using namespace dolfinx;

CavityVolumes::CavityVolumes(const HeartModel& model, std::shared_ptr<const fem::Function<double>> u)
{
  if (!u)
  {
    auto V = std::make_shared<fem::FunctionSpace>(fem::create_functionspace(
        functionspace_form_cavity_volume_p1_myocardium, "u", model.mesh));
    u = std::make_shared<fem::Function<double>>(V);
  }
  const bool p2 = lagrange_degree(*u->function_space()) == 2;
  const auto vector = [](const std::array<double, 3>& v)
  {
    return std::make_shared<const fem::Constant<double>>(
        std::vector<double>(v.begin(), v.end()));
  };
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>>
      constants = {{"base_point", vector(model.base_point)},
                   {"base_normal", vector(model.base_normal)}};
  const ufcx_form* forms[2][3]
      = {{form_cavity_volume_p1_lv_cavity, form_cavity_volume_p1_rv_cavity,
          form_cavity_volume_p1_myocardium},
         {form_cavity_volume_p2_lv_cavity, form_cavity_volume_p2_rv_cavity,
          form_cavity_volume_p2_myocardium}};
  for (const ufcx_form* form : forms[p2])
    _forms.push_back(std::make_shared<fem::Form<double>>(fem::create_form<double>(
        *form, {}, {{"u", u}}, constants,
        {{fem::IntegralType::exterior_facet, model.boundary.get()}}, model.mesh)));
}

Volumes CavityVolumes::measure() const
{
  double v[3];
  for (int i = 0; i < 3; ++i)
    v[i] = fem::assemble_scalar(*_forms[i]);
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_DOUBLE, MPI_SUM, _forms[0]->mesh()->comm());
  return {v[0], v[1], v[2]};
}

Volumes measure_volumes(const HeartModel& model, std::shared_ptr<const fem::Function<double>> u)
{
  return CavityVolumes(model, u).measure();
}
} // namespace heart
