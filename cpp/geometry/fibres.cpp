#include "geometry/fibres.h"
#include "geometry/aha_segments.h"
#include "geometry/transmural_laplace.h"

#include <dolfinx/fem/utils.h>
#include <fibres_p1.h>
#include <fibres_p2.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The rule's expressions f0, s0, n0 and depth, compiled at the material
/// points of a degree.
enum Output
{
  f0_output,
  s0_output,
  n0_output,
  depth_output
};

const ufcx_expression& generated(int degree, Output which)
{
  const ufcx_expression* p1[] = {expression_fibres_p1_f0, expression_fibres_p1_s0,
                                 expression_fibres_p1_n0, expression_fibres_p1_depth};
  const ufcx_expression* p2[] = {expression_fibres_p2_f0, expression_fibres_p2_s0,
                                 expression_fibres_p2_n0, expression_fibres_p2_depth};
  return *(degree == 1 ? p1 : p2)[which];
}

fem::Expression<double> rule_expression(const FibreRule& rule, int degree, Output which,
                                        std::shared_ptr<const mesh::Mesh> mesh)
{
  const auto radians = [](double deg)
  { return std::make_shared<const fem::Constant<double>>(deg * M_PI / 180); };
  const std::map<std::string, std::shared_ptr<const fem::Function<double>>> w
      = {{"phi_lv", rule.phi_lv}, {"phi_rv", rule.phi_rv}, {"rv_wall", rule.rv_wall}};
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> c
      = {{"endo_angle", radians(rule.endo_deg)},
         {"epi_angle", radians(rule.epi_deg)},
         {"long_axis", std::make_shared<const fem::Constant<double>>(
                           std::vector<double>(rule.long_axis.begin(), rule.long_axis.end()))}};
  return fem::create_expression<double>(generated(degree, which), w, c, mesh);
}
} // namespace

void compute_fibres(HeartModel& model, const std::vector<std::int32_t>& in_rv_wall,
                    double endo_deg, double epi_deg)
{
  auto DG0 = dg0_space(model.mesh, 1);
  auto rv_wall = std::make_shared<fem::Function<double>>(DG0);
  auto values = rv_wall->x()->mutable_array();
  for (std::size_t c = 0; c < in_rv_wall.size(); ++c)
    values[DG0->dofmap()->cell_dofs(c)[0]] = in_rv_wall[c];
  const auto [phi_lv, phi_rv] = transmural_fields(*model.boundary);
  model.fibre_rule = std::make_shared<const FibreRule>(
      FibreRule{phi_lv, phi_rv, rv_wall, endo_deg, epi_deg, model.base_normal});
  // The centroids are the material points of P1.
  const auto evaluate = [&](Output which, int components, const char* name)
  {
    auto f = std::make_shared<fem::Function<double>>(dg0_space(model.mesh, components));
    f->name = name;
    f->interpolate(rule_expression(*model.fibre_rule, 1, which, model.mesh));
    return f;
  };
  model.f0 = evaluate(f0_output, 3, "f0");
  model.s0 = evaluate(s0_output, 3, "s0");
  model.n0 = evaluate(n0_output, 3, "n0");
  model.depth = evaluate(depth_output, 1, "depth");
}

void compute_fibres_by_segment(HeartModel& model, double endo_deg, double epi_deg)
{
  std::vector<std::int32_t> in_rv(model.segment->values().size());
  for (std::size_t c = 0; c < in_rv.size(); ++c)
    in_rv[c] = model.segment->values()[c] == rv_free_wall_segment;
  compute_fibres(model, in_rv, endo_deg, epi_deg);
}

PointFibres fibres_at(const HeartModel& model, const MaterialPoints& points)
{
  PointFibres fibres;
  const std::pair<std::shared_ptr<fem::Function<double>>*, const fem::Function<double>*> frame[]
      = {{&fibres.f0, model.f0.get()}, {&fibres.s0, model.s0.get()}, {&fibres.n0, model.n0.get()}};
  for (int k = 0; k < 3; ++k)
  {
    auto& [to, per_cell] = frame[k];
    *to = std::make_shared<fem::Function<double>>(points.space(3));
    if (model.fibre_rule)
    {
      points.assign(points.evaluate(rule_expression(*model.fibre_rule, points.degree(), Output(k),
                                                    model.mesh)),
                    **to);
      continue;
    }
    const auto x = per_cell->x()->array();
    const auto& cell_dofs = *per_cell->function_space()->dofmap();
    const auto dofs = points.point_dofs(*(*to)->function_space());
    auto y = (*to)->x()->mutable_array();
    for (std::size_t i = 0; i < dofs.size(); ++i)
    {
      const std::int32_t from = cell_dofs.cell_dofs(i / points.per_cell())[0];
      for (int j = 0; j < 3; ++j)
        y[3 * dofs[i] + j] = x[3 * from + j];
    }
  }
  return fibres;
}
} // namespace heart
