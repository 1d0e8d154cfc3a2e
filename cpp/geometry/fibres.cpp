#include "geometry/fibres.h"
#include "geometry/aha_segments.h"
#include "geometry/transmural_laplace.h"

#include <dolfinx/fem/utils.h>
#include <fibres.h>

namespace heart
{
using namespace dolfinx;

namespace
{
std::shared_ptr<fem::Function<double>>
evaluate(const ufcx_expression& e, const std::shared_ptr<fem::FunctionSpace>& V,
         const std::map<std::string, std::shared_ptr<const fem::Function<double>>>& w,
         const std::map<std::string, std::shared_ptr<const fem::Constant<double>>>& c,
         const std::string& name)
{
  auto f = std::make_shared<fem::Function<double>>(V);
  f->name = name;
  f->interpolate(fem::create_expression<double>(e, w, c, V->mesh()));
  return f;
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
  const auto radians = [](double deg)
  { return std::make_shared<const fem::Constant<double>>(deg * M_PI / 180); };
  const std::map<std::string, std::shared_ptr<const fem::Function<double>>> w
      = {{"phi_lv", phi_lv}, {"phi_rv", phi_rv}, {"rv_wall", rv_wall}};
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> c
      = {{"endo_angle", radians(endo_deg)},
         {"epi_angle", radians(epi_deg)},
         {"long_axis", std::make_shared<const fem::Constant<double>>(std::vector<double>(
                           model.base_normal.begin(), model.base_normal.end()))}};
  auto DG0v = dg0_space(model.mesh, 3);
  model.f0 = evaluate(*expression_fibres_f0, DG0v, w, c, "f0");
  model.s0 = evaluate(*expression_fibres_s0, DG0v, w, c, "s0");
  model.n0 = evaluate(*expression_fibres_n0, DG0v, w, c, "n0");
  model.depth = evaluate(*expression_fibres_depth, DG0, w, c, "depth");
}

void compute_fibres_by_segment(HeartModel& model, double endo_deg, double epi_deg)
{
  std::vector<std::int32_t> in_rv(model.segment->values().size());
  for (std::size_t c = 0; c < in_rv.size(); ++c)
    in_rv[c] = model.segment->values()[c] == rv_free_wall_segment;
  compute_fibres(model, in_rv, endo_deg, epi_deg);
}
} // namespace heart
