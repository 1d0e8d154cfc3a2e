#include "mechanics/mechanics_problem.h"
#include "io/errors.h"
#include "io/units.h"
#include "geometry/boundary_tags.h"
#include "mechanics/active_law.h"

#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/petsc.h>
#include <fmt/format.h>
#include <mechanics_p1.h>
#include <mechanics_p2.h>
#include <mechanics_ps.h>
#include <mechanics_th.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The generated forms of one variant (p1, p2, th: Taylor-Hood, ps:
/// stabilised P1/P1) and law; the energy is the displacement
/// formulation's only (null otherwise).
struct GeneratedForms
{
  ufcx_form *R, *J;
  ufcx_expression* P;
  ufcx_function_space* (*space)(const char*);
  ufcx_form *Rdyn, *Jdyn, *energy;
};

#define FORMS(p, law, energy)                                                              \
  GeneratedForms                                                                           \
  {                                                                                        \
    form_mechanics_##p##_R_##law, form_mechanics_##p##_J_##law,                            \
        expression_mechanics_##p##_P_##law, functionspace_form_mechanics_##p##_R_##law,    \
        form_mechanics_##p##_Rdyn_##law, form_mechanics_##p##_Jdyn_##law, energy           \
  }
#define DISPLACEMENT_FORMS(p, law) FORMS(p, law, form_mechanics_##p##_energy_##law)
#define MIXED_FORMS(p, law) FORMS(p, law, nullptr)

GeneratedForms generated(const std::string& variant, const std::string& law)
{
  const std::map<std::pair<std::string, std::string>, GeneratedForms> forms = {
      {{"p1", "mooney-rivlin"}, DISPLACEMENT_FORMS(p1, mooney_rivlin)},
      {{"p1", "guccione"}, DISPLACEMENT_FORMS(p1, guccione)},
      {{"p1", "holzapfel-ogden"}, DISPLACEMENT_FORMS(p1, holzapfel_ogden)},
      {{"p2", "mooney-rivlin"}, DISPLACEMENT_FORMS(p2, mooney_rivlin)},
      {{"p2", "guccione"}, DISPLACEMENT_FORMS(p2, guccione)},
      {{"p2", "holzapfel-ogden"}, DISPLACEMENT_FORMS(p2, holzapfel_ogden)},
      {{"th", "mooney-rivlin"}, MIXED_FORMS(th, mooney_rivlin)},
      {{"th", "guccione"}, MIXED_FORMS(th, guccione)},
      {{"th", "holzapfel-ogden"}, MIXED_FORMS(th, holzapfel_ogden)},
      {{"ps", "mooney-rivlin"}, MIXED_FORMS(ps, mooney_rivlin)},
      {{"ps", "guccione"}, MIXED_FORMS(ps, guccione)},
      {{"ps", "holzapfel-ogden"}, MIXED_FORMS(ps, holzapfel_ogden)}};
  return forms.at({variant, law});
}
#undef MIXED_FORMS
#undef DISPLACEMENT_FORMS
#undef FORMS

#define STEP_FORMS(p)                                                                      \
  StepForms                                                                                \
  {                                                                                        \
    form_mechanics_##p##_lv_pressure_load, form_mechanics_##p##_rv_pressure_load,          \
        form_mechanics_##p##_Rdyn_du_prev_viscous, form_mechanics_##p##_Rdyn_du_prev_motion, \
        form_mechanics_##p##_Rdyn_dv_prev, form_mechanics_##p##_Rdyn_dsigma                \
  }
const std::map<std::string, StepForms> step_forms_of = {
    {"p1", STEP_FORMS(p1)}, {"p2", STEP_FORMS(p2)}, {"th", STEP_FORMS(th)}, {"ps", STEP_FORMS(ps)}};
#undef STEP_FORMS

/// The variant of the forms: a mixed formulation, or the displacement's
/// degree.
std::string variant(const std::string& formulation, int degree)
{
  if (formulation == "taylor-hood")
    return "th";
  if (formulation == "p1p1-stabilised")
    return "ps";
  return fmt::format("p{}", degree);
}

/// The displacement degree of a mixed formulation.
const std::map<std::string, int> mixed_degree = {{"taylor-hood", 2}, {"p1p1-stabilised", 1}};

/// The law's shear modulus at rest (Pa), which scales the pressure
/// stabilisation: 2 (c1 + c2) for Mooney-Rivlin; C b_t / 2 for Guccione (its
/// transverse shear: W = C/2 Q near rest); a for Holzapfel-Ogden (its
/// isotropic part is neo-Hookean near rest).
double shear_modulus(const std::string& law, const std::map<std::string, double>& k)
{
  if (law == "mooney-rivlin")
    return 2 * (k.at("c1") + k.at("c2"));
  if (law == "guccione")
    return k.at("guccione_C") * k.at("bt") / 2;
  return k.at("a");
}
} // namespace

MechanicsParameters MechanicsParameters::from_config(const Config& c)
{
  MechanicsParameters p;
  p.degree = c.integer("mechanics.degree");
  p.law = c.string("material.law");
  p.formulation = c.string("mechanics.formulation");
  p.incompressible = c.boolean("material.incompressible");
  p.pressure_stabilisation = c.real("mechanics.pressure_stabilisation");
  using units::kpa;
  constexpr double per_mm = 1 / units::mm;
  const std::pair<const char*, const char*> kpa_keys[] = {
      {"c1", "material.c1_kpa"},         {"c2", "material.c2_kpa"},
      {"guccione_C", "material.guccione_c_kpa"}, {"a", "material.ho_a_kpa"},
      {"a_f", "material.ho_af_kpa"},     {"a_s", "material.ho_as_kpa"},
      {"a_fs", "material.ho_afs_kpa"},   {"kappa", "material.kappa_kpa"}};
  for (auto [name, key] : kpa_keys)
    p.constants[name] = c.real(key) * kpa;
  const std::pair<const char*, const char*> plain_keys[] = {
      {"bf", "material.guccione_bf"}, {"bt", "material.guccione_bt"},
      {"bfs", "material.guccione_bfs"}, {"b", "material.ho_b"},
      {"b_f", "material.ho_bf"},      {"b_s", "material.ho_bs"},
      {"b_fs", "material.ho_bfs"}};
  for (auto [name, key] : plain_keys)
    p.constants[name] = c.real(key);
  p.constants["epi_spring"] = c.real("boundary.epi_spring_kpa_per_mm") * kpa * per_mm;
  p.constants["epi_damping"] = c.real("boundary.epi_damping_kpa_s_per_mm") * kpa * per_mm;
  p.constants["rho"] = c.real("material.density_kg_per_m3");
  p.constants["eta"] = c.real("material.eta_kpa_s") * kpa;
  p.constants["viscous_weight"] = 0.5; // backward Euler's; the beat sets its scheme's
  // The springs act where the base condition leaves the base free: in the
  // plane for sliding and robin, along the normal for robin alone.
  const std::string& base = c.string("boundary.base");
  const bool in_plane = base != "fixed", normal = base == "robin";
  const auto per_area = [&](bool active, const char* key)
  { return active ? c.real(key) * kpa * per_mm : 0.0; };
  p.constants["base_spring"] = per_area(in_plane, "boundary.base_spring_kpa_per_mm");
  p.constants["base_damping"] = per_area(in_plane, "boundary.base_damping_kpa_s_per_mm");
  p.constants["base_normal_spring"] = per_area(normal, "boundary.base_normal_spring_kpa_per_mm");
  p.constants["base_normal_damping"]
      = per_area(normal, "boundary.base_normal_damping_kpa_s_per_mm");
  return p;
}

MechanicsProblem::MechanicsProblem(const HeartModel& model, const MechanicsParameters& p,
                                   const ActiveLaw* dynamic)
    : _model(model), _law(p.law), _variant(variant(p.formulation, p.degree))
{
  const bool with_pressure = mixed_degree.count(p.formulation) > 0;
  if (with_pressure and p.degree != mixed_degree.at(p.formulation))
    throw InputError(fmt::format("mechanics.formulation = \"{}\" needs mechanics.degree = {} "
                                 "(it is {})",
                                 p.formulation, mixed_degree.at(p.formulation), p.degree));
  // Without shear stiffness at rest the material holds no shape (and the
  // pressure stabilisation, scaled by its inverse, is infinite).
  const std::map<std::string, std::string> shear_keys
      = {{"mooney-rivlin", "material.c1_kpa + material.c2_kpa"},
         {"guccione", "material.guccione_bt"},
         {"holzapfel-ogden", "material.ho_a_kpa"}};
  if (shear_modulus(p.law, p.constants) <= 0)
    throw InputError(fmt::format("material.law = \"{}\" has no shear stiffness at rest: set "
                                 "{} > 0",
                                 p.law, shear_keys.at(p.law)));
  if (p.incompressible and !with_pressure)
    throw InputError("material.incompressible = true needs a pressure unknown: set "
                     "mechanics.formulation = \"taylor-hood\" or \"p1p1-stabilised\" (the "
                     "displacement formulation holds the volume by the penalty "
                     "material.kappa_kpa)");
  const GeneratedForms g = generated(_variant, p.law);
  if (with_pressure)
  {
    auto W = std::make_shared<fem::FunctionSpace>(
        fem::create_functionspace(g.space, "w", model.mesh));
    auto [V, entries] = W->sub({0})->collapse();
    _W = W;
    _V = std::make_shared<const fem::FunctionSpace>(std::move(V));
    _displacement_entries = std::move(entries);
    _pressure_entries = W->sub({1})->collapse().second;
    solution = std::make_shared<fem::Function<double>>(_W);
    solution->name = "displacement and pressure";
    u = std::make_shared<fem::Function<double>>(_V);
  }
  else
  {
    _W = _V = displacement_space(model, p.degree);
    solution = u = std::make_shared<fem::Function<double>>(_V);
  }
  u->name = "displacement";
  // The beat's law lives at the points of this degree with their fibres.
  if (dynamic)
  {
    _points = dynamic->points();
    _fibres = dynamic->fibres();
  }
  else
  {
    _points = std::make_shared<const MaterialPoints>(model.mesh, p.degree);
    _fibres = fibres_at(model, *_points);
  }
  if (_points->degree() != p.degree)
    throw std::logic_error("an active law of another degree than the mechanics'");
  active_tension = std::make_shared<fem::Function<double>>(_points->space(1));
  for (const auto& [name, value] : p.constants)
    _constants[name] = std::make_shared<fem::Constant<double>>(value);
  for (const char* load : {"lv_pressure", "rv_pressure"})
    _constants[load] = std::make_shared<fem::Constant<double>>(0.0);
  _constants["base_normal"] = std::make_shared<fem::Constant<double>>(
      std::vector<double>(model.base_normal.begin(), model.base_normal.end()));
  if (with_pressure)
  {
    _constants["compressibility"] = std::make_shared<fem::Constant<double>>(
        p.incompressible ? 0.0 : 1 / p.constants.at("kappa"));
    const double mu = shear_modulus(p.law, p.constants);
    // Taylor-Hood is stable without.
    _constants["pressure_stabilisation"] = std::make_shared<fem::Constant<double>>(
        p.formulation == "p1p1-stabilised" ? p.pressure_stabilisation / mu : 0.0);
    _constants["constraint_scale"] = std::make_shared<fem::Constant<double>>(mu / units::mm);
  }

  _coefficients = {{"u", u},
                   {"w", solution},
                   {"f0", _fibres.f0},
                   {"s0", _fibres.s0},
                   {"n0", _fibres.n0},
                   {"active_tension", active_tension}};
  if (dynamic)
  {
    const ActiveLaw& a = *dynamic;
    u_prev = std::make_shared<fem::Function<double>>(_V);
    v_prev = std::make_shared<fem::Function<double>>(_V);
    _coefficients.insert({{"u_prev", u_prev}, {"v_prev", v_prev},
                          {"activation", a.activation}, {"sigma0", a.sigma0}, {"k0", a.k0},
                          {"kc_prev", a.kc}, {"tauc_prev", a.tauc}, {"ec_prev", a.ec},
                          {"ec_rate_prev", a.ec_rate}});
    _law_constants = a.constants();
  }
  _R = bind(dynamic ? *g.Rdyn : *g.R, {_W});
  _J = bind(dynamic ? *g.Jdyn : *g.J, {_W, _W});
}

void MechanicsProblem::displacement_changed()
{
  if (mixed())
    std::ranges::copy(displacement_part(solution->x()->array()), u->x()->mutable_array().begin());
}

la::Vector<double> MechanicsProblem::solution_vector() const
{
  return la::Vector<double>(_W->dofmap()->index_map, _W->dofmap()->index_map_bs());
}

namespace
{
std::vector<double> gathered(std::span<const double> w, const std::vector<std::int32_t>& entries)
{
  std::vector<double> part(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i)
    part[i] = w[entries[i]];
  return part;
}
} // namespace

std::vector<double> MechanicsProblem::displacement_part(std::span<const double> w) const
{
  return mixed() ? gathered(w, _displacement_entries) : std::vector<double>(w.begin(), w.end());
}

std::vector<double> MechanicsProblem::pressure_part(std::span<const double> w) const
{
  return gathered(w, _pressure_entries);
}

void MechanicsProblem::join(std::span<const double> u_part, std::span<const double> p_part,
                            std::span<double> w) const
{
  if (!mixed())
  {
    std::ranges::copy(u_part, w.begin());
    return;
  }
  for (std::size_t i = 0; i < _displacement_entries.size(); ++i)
    w[_displacement_entries[i]] = u_part[i];
  for (std::size_t i = 0; i < p_part.size(); ++i)
    w[_pressure_entries[i]] = p_part[i];
}

void MechanicsProblem::set_solution(std::span<const double> u_part, std::span<const double> p_part)
{
  join(u_part, p_part, solution->x()->mutable_array());
  displacement_changed();
}

StepForms MechanicsProblem::step_forms() const { return step_forms_of.at(_variant); }

std::shared_ptr<fem::Form<double>>
MechanicsProblem::bind(const ufcx_form& form,
                       const std::vector<std::shared_ptr<const fem::FunctionSpace>>& spaces) const
{
  return std::make_shared<fem::Form<double>>(
      fem::create_form<double>(form, spaces, _coefficients, form_constants(), form_subdomains()));
}

std::map<std::string, std::shared_ptr<const fem::Constant<double>>>
MechanicsProblem::form_constants() const
{
  std::map<std::string, std::shared_ptr<const fem::Constant<double>>> all(_constants.begin(),
                                                                          _constants.end());
  all.insert(_law_constants.begin(), _law_constants.end());
  return all;
}

std::map<fem::IntegralType, const mesh::MeshTags<int>*> MechanicsProblem::form_subdomains() const
{
  return {{fem::IntegralType::exterior_facet, _model.boundary.get()}};
}

void MechanicsProblem::set(const std::string& name, double value)
{
  auto it = _constants.find(name);
  if (it == _constants.end())
    throw std::logic_error("no constant " + name + " of the mechanics forms to set"
                           + (_law_constants.count(name) ? " (the active law sets it)" : ""));
  it->second->value = {value};
}

void MechanicsProblem::set_bcs(std::vector<std::shared_ptr<const fem::DirichletBC<double>>> bcs)
{
  _bcs = std::move(bcs);
}

void MechanicsProblem::residual(la::Vector<double>& b) const
{
  b.set(0);
  fem::assemble_vector(b.mutable_array(), *_R);
  b.scatter_rev(std::plus<double>());
  fem::set_bc<double>(b.mutable_array(), _bcs, solution->x()->array(), -1.0);
}

void MechanicsProblem::jacobian(FormMatrix& A) const
{
  A.assemble(_bcs);
}

std::shared_ptr<fem::Function<double>> MechanicsProblem::first_piola_stress() const
{
  const GeneratedForms g = generated(_variant, _law);
  auto P = std::make_shared<fem::Function<double>>(dg0_space(_model.mesh, 9));
  _points->cell_means(_points->evaluate(fem::create_expression<double>(
                          *g.P, _coefficients, form_constants(), _model.mesh)),
                      *P);
  return P;
}

double MechanicsProblem::mechanical_energy(std::shared_ptr<const fem::Function<double>> displacement,
                                           std::shared_ptr<const fem::Function<double>> velocity) const
{
  const GeneratedForms g = generated(_variant, _law);
  if (!g.energy)
    throw std::logic_error("no energy form for a mixed formulation");
  const std::map<std::string, std::shared_ptr<const fem::Function<double>>> w
      = {{"u", displacement}, {"v_state", velocity}, {"f0", _fibres.f0}, {"s0", _fibres.s0},
         {"n0", _fibres.n0}};
  const fem::Form<double> energy = fem::create_form<double>(
      *g.energy, {}, w, form_constants(), form_subdomains(), _model.mesh);
  double E = fem::assemble_scalar(energy);
  MPI_Allreduce(MPI_IN_PLACE, &E, 1, MPI_DOUBLE, MPI_SUM, _model.mesh->comm());
  return E;
}

std::shared_ptr<fem::FunctionSpace> displacement_space(const HeartModel& model, int degree)
{
  // Every law of a degree has the same space.
  return std::make_shared<fem::FunctionSpace>(
      fem::create_functionspace(generated(variant("displacement", degree), "mooney-rivlin").space,
                                "u", model.mesh));
}

std::vector<std::shared_ptr<const fem::DirichletBC<double>>>
base_condition(const MechanicsProblem& problem, const std::string& kind)
{
  const HeartModel& model = problem.model();
  const std::vector<std::int32_t> base = model.boundary->find(tags::base);
  // One condition per held component of the displacement, which is the
  // solution or, for a mixed formulation, its first part.
  const auto W = problem.solution_space();
  const auto held = [&](int k)
  {
    auto Wk = problem.mixed() ? W->sub({0})->sub({k}) : W->sub({k});
    return std::make_shared<const fem::DirichletBC<double>>(
        0.0, fem::locate_dofs_topological(*Wk, 2, base), Wk);
  };
  if (kind == "fixed")
    return {held(0), held(1), held(2)};
  if (kind == "robin")
    return {};
  // Sliding holds the z component of the base dofs: a condition on u . n
  // for any other normal would couple the components of a node.
  const auto& n = model.base_normal;
  if (std::abs(n[2]) < 1 - 1e-12)
    throw InputError(fmt::format(
        "boundary.base = \"sliding\" holds the base along z, but this mesh's base normal is "
        "({:.4f}, {:.4f}, {:.4f}): use boundary.base = \"robin\" (springs in all directions)",
        n[0], n[1], n[2]));
  return {held(2)};
}
} // namespace heart
