#include "mechanics/active_law.h"
#include "io/units.h"
#include "mechanics/dof_vectors.h"

#include <dolfinx/fem/utils.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The law's generated expressions and their number of components.
enum Output
{
  update_output,       ///< new k_c, tau_c, e_c, sigma_1D
  fibre_strain_output, ///< e_1D
  partials_output      ///< d(k_c, tau_c, e_c, sigma_1D)/d(e_1D, inputs)
};
constexpr int components[] = {4, 1, law_outputs * law_partial_inputs};

const ufcx_expression& generated(int degree, int which)
{
  const ufcx_expression* p1[] = {expression_mechanics_p1_law_update,
                                 expression_mechanics_p1_fibre_strain,
                                 expression_mechanics_p1_law_partials};
  const ufcx_expression* p2[] = {expression_mechanics_p2_law_update,
                                 expression_mechanics_p2_fibre_strain,
                                 expression_mechanics_p2_law_partials};
  return *(degree == 1 ? p1 : p2)[which];
}
} // namespace

std::vector<double> configured_segment_sigma0(const Config& config)
{
  std::vector<double> s = config.numbers("active.segment_sigma0_kpa");
  if (s.empty())
    s.assign(18, config.real("active.sigma0_kpa"));
  for (double& x : s)
    x *= units::kpa;
  return s;
}

Contractility configured_contractility(const Config& config, const std::vector<int>& segment_of_dofs)
{
  const std::vector<double> sigma_segments = configured_segment_sigma0(config);
  const double ratio = config.real("active.k0_ratio");
  Contractility c;
  for (int segment : segment_of_dofs)
  {
    c.sigma0.push_back(sigma_segments.at(segment - 1));
    c.k0.push_back(ratio * c.sigma0.back());
  }
  return c;
}

ActiveLawParameters ActiveLawParameters::from_config(const Config& c)
{
  const double Es = c.real("active.series_modulus_kpa") * units::kpa;
  return {c.real("active.alpha"), c.real("active.mu_kpa_s") * units::kpa, Es > 0 ? 1 / Es : 0.0,
          c.real("active.xi0")};
}

ActiveLaw::ActiveLaw(const HeartModel& model, int degree, const ActiveLawParameters& p)
    : _model(model), _points(std::make_shared<MaterialPoints>(model.mesh, degree)),
      _fibres(fibres_at(model, *_points))
{
  auto Q = _points->space(1);
  for (auto* f : {&activation, &sigma0, &k0, &kc, &tauc, &ec, &ec_rate, &stress})
    *f = std::make_shared<fem::Function<double>>(Q);
  _dofs = _points->point_dofs(*Q);
  _constants = {{"alpha", std::make_shared<fem::Constant<double>>(p.alpha)},
                {"mu_active", std::make_shared<fem::Constant<double>>(p.mu)},
                {"series_compliance", std::make_shared<fem::Constant<double>>(p.series_compliance)},
                {"xi0", std::make_shared<fem::Constant<double>>(p.xi0)},
                {"dt", std::make_shared<fem::Constant<double>>(1.0)}};
}

std::vector<std::vector<double>>
ActiveLaw::evaluate(int which, std::shared_ptr<const fem::Function<double>> u) const
{
  if (lagrange_degree(*u->function_space()) != _points->degree())
    throw std::logic_error("a displacement of another degree than the active law's");
  std::map<std::string, std::shared_ptr<const fem::Function<double>>> w
      = {{"u", u},           {"f0", _fibres.f0},       {"activation", activation},
         {"sigma0", sigma0}, {"k0", k0},               {"kc_prev", kc},
         {"tauc_prev", tauc}, {"ec_prev", ec},         {"ec_rate_prev", ec_rate}};
  const auto c = constants();
  const int n = components[which];
  const std::vector<double> values = _points->evaluate(
      fem::create_expression<double>(generated(_points->degree(), which), w, c, _model.mesh));
  std::vector<std::vector<double>> v(n, std::vector<double>(_dofs.size()));
  for (std::size_t i = 0; i < _dofs.size(); ++i)
    for (int k = 0; k < n; ++k)
      v[k][_dofs[i]] = values[i * n + k];
  return v;
}

ActiveState ActiveLaw::relaxed(std::shared_ptr<const fem::Function<double>> u) const
{
  const std::vector<double> zero(kc->x()->array().size(), 0.0);
  // With no active stress, e_c = e_1D is the law's steady state.
  return {zero, zero, evaluate(fibre_strain_output, u)[0], zero, zero, zero, zero};
}

void ActiveLaw::set_time_step(double dt) { _constants.at("dt")->value = {dt}; }

ActiveState ActiveLaw::next(std::shared_ptr<const fem::Function<double>> u) const
{
  auto v = evaluate(update_output, u);
  return {std::move(v[0]), std::move(v[1]), std::move(v[2]), {}, std::move(v[3]), {}, {}};
}

std::vector<std::vector<double>> ActiveLaw::partials(std::shared_ptr<const fem::Function<double>> u) const
{
  return evaluate(partials_output, u);
}

void ActiveLaw::load(const ActiveState& s)
{
  for (auto [f, v] : {std::pair{kc.get(), &s.kc}, std::pair{tauc.get(), &s.tauc},
                      std::pair{ec.get(), &s.ec}, std::pair{ec_rate.get(), &s.ec_rate},
                      std::pair{stress.get(), &s.stress}})
    copy(*v, *f);
}

std::shared_ptr<fem::Function<double>> ActiveLaw::per_cell(const fem::Function<double>& field,
                                                           const std::string& name) const
{
  auto f = std::make_shared<fem::Function<double>>(dg0_space(_model.mesh, 1));
  f->name = name;
  _points->cell_means(_points->values(field), *f);
  return f;
}
} // namespace heart
