#include "mechanics/active_law.h"

#include <dolfinx/fem/utils.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>

namespace heart
{
using namespace dolfinx;

namespace
{
enum Output { kc_output, tauc_output, ec_output, stress_output, fibre_strain_output };

const ufcx_expression& generated(int degree, int which)
{
  const ufcx_expression* p1[] = {expression_mechanics_p1_kc_new, expression_mechanics_p1_tauc_new,
                                 expression_mechanics_p1_ec_new, expression_mechanics_p1_sigma_1D,
                                 expression_mechanics_p1_fibre_strain};
  const ufcx_expression* p2[] = {expression_mechanics_p2_kc_new, expression_mechanics_p2_tauc_new,
                                 expression_mechanics_p2_ec_new, expression_mechanics_p2_sigma_1D,
                                 expression_mechanics_p2_fibre_strain};
  return *(degree == 1 ? p1 : p2)[which];
}
} // namespace

ActiveLawParameters ActiveLawParameters::from_config(const Config& c)
{
  const double Es = c.real("active.series_modulus_kpa") * 1e3;
  return {c.real("active.alpha"), c.real("active.mu_kpa_s") * 1e3, Es > 0 ? 1 / Es : 0.0,
          c.real("active.xi0")};
}

ActiveLaw::ActiveLaw(const HeartModel& model, const ActiveLawParameters& p) : _model(model)
{
  auto Q = dg0_space(model.mesh, 1);
  for (auto* f : {&activation, &sigma0, &k0, &kc, &tauc, &ec, &ec_rate, &stress})
    *f = std::make_shared<fem::Function<double>>(Q);
  activation->name = "electrical_input";
  stress->name = "fibre_stress";
  _constants = {{"alpha", std::make_shared<fem::Constant<double>>(p.alpha)},
                {"mu_active", std::make_shared<fem::Constant<double>>(p.mu)},
                {"series_compliance", std::make_shared<fem::Constant<double>>(p.series_compliance)},
                {"xi0", std::make_shared<fem::Constant<double>>(p.xi0)},
                {"dt", std::make_shared<fem::Constant<double>>(1.0)}};
}

std::shared_ptr<fem::Function<double>>
ActiveLaw::evaluate(int which, std::shared_ptr<const fem::Function<double>> u, double dt) const
{
  _constants.at("dt")->value = {dt};
  const int degree = u->function_space()->element()->space_dimension() == 30 ? 2 : 1;
  const std::map<std::string, std::shared_ptr<const fem::Function<double>>> w
      = {{"u", u},           {"f0", _model.f0},        {"activation", activation},
         {"sigma0", sigma0}, {"k0", k0},               {"kc_prev", kc},
         {"tauc_prev", tauc}, {"ec_prev", ec},         {"ec_rate_prev", ec_rate}};
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> c(_constants.begin(),
                                                                               _constants.end());
  auto out = std::make_shared<fem::Function<double>>(
      std::const_pointer_cast<fem::FunctionSpace>(kc->function_space()));
  out->interpolate(fem::create_expression<double>(generated(degree, which), w, c, _model.mesh));
  return out;
}

std::shared_ptr<fem::Function<double>>
ActiveLaw::fibre_stress(std::shared_ptr<const fem::Function<double>> u, double dt) const
{
  return evaluate(stress_output, u, dt);
}

namespace
{
std::vector<double> values(const fem::Function<double>& f)
{
  return {f.x()->array().begin(), f.x()->array().end()};
}
} // namespace

ActiveState ActiveLaw::relaxed(std::shared_ptr<const fem::Function<double>> u) const
{
  const std::vector<double> zero(kc->x()->array().size(), 0.0);
  // With no active stress, e_c = e_1D is the law's steady state.
  return {zero, zero, values(*evaluate(fibre_strain_output, u, 1)), zero, zero};
}

ActiveState ActiveLaw::next(std::shared_ptr<const fem::Function<double>> u, double dt) const
{
  ActiveState s = {values(*evaluate(kc_output, u, dt)), values(*evaluate(tauc_output, u, dt)),
                   values(*evaluate(ec_output, u, dt)), {}, values(*evaluate(stress_output, u, dt))};
  const auto e0 = ec->x()->array();
  s.ec_rate.resize(e0.size());
  for (std::size_t i = 0; i < e0.size(); ++i)
    s.ec_rate[i] = (s.ec[i] - e0[i]) / dt;
  return s;
}

void ActiveLaw::load(const ActiveState& s)
{
  for (auto [f, v] : {std::pair{kc.get(), &s.kc}, std::pair{tauc.get(), &s.tauc},
                      std::pair{ec.get(), &s.ec}, std::pair{ec_rate.get(), &s.ec_rate},
                      std::pair{stress.get(), &s.stress}})
    std::copy(v->begin(), v->end(), f->x()->mutable_array().begin());
}
} // namespace heart
