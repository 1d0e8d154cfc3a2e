// The quasi-static mechanics core against closed forms, finite differences
// and its own convergence. Collective: runs serially and on two ranks.
#include "geometry/boundary_tags.h"
#include "geometry/cavity_volumes.h"
#include "geometry/landmarks.h"
#include "io/units.h"
#include "mechanics/active_law.h"
#include "mechanics/load_stepping.h"
#include "mechanics/time_scheme.h"
#include "hemispherical_shell.h"

#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/petsc.h>
#include <dolfinx/mesh/generation.h>
#include <dolfinx/mesh/utils.h>
#include <functional>
#include <gtest/gtest.h>
#include <numeric>
#include <xtensor/xmath.hpp>
#include <xtensor/xview.hpp>

using namespace heart;
using namespace dolfinx;
using Diagonal = std::array<double, 3>;

namespace
{
using units::kpa;

double max_over_ranks(double v)
{
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return v;
}

/// A unit cube with fibres along x, sheets along y and no tagged facets.
HeartModel unit_cube()
{
  HeartModel m;
  m.mesh = std::make_shared<mesh::Mesh>(mesh::create_box(MPI_COMM_WORLD, {{{0, 0, 0}, {1, 1, 1}}},
                                                         {3, 3, 3}, mesh::CellType::tetrahedron,
                                                         mesh::GhostMode::shared_facet));
  m.mesh->topology_mutable().create_connectivity(2, 3);
  m.boundary = std::make_shared<mesh::MeshTags<std::int32_t>>(m.mesh, 2, std::vector<std::int32_t>{},
                                                              std::vector<std::int32_t>{});
  auto Q = dg0_space(m.mesh, 3);
  const auto constant = [&](Diagonal d)
  {
    auto f = std::make_shared<fem::Function<double>>(Q);
    f->interpolate([d](auto&& x) -> xt::xarray<double>
                   {
                     xt::xarray<double> v = xt::zeros<double>({std::size_t(3), x.shape(1)});
                     for (std::size_t i = 0; i < x.shape(1); ++i)
                       for (int k = 0; k < 3; ++k)
                         v(k, i) = d[k];
                     return v;
                   });
    return f;
  };
  m.f0 = constant({1, 0, 0});
  m.s0 = constant({0, 1, 0});
  m.n0 = constant({0, 0, 1});
  m.base_normal = {0, 0, 1};
  // Every cell in segment 1.
  const auto cells = m.mesh->topology().index_map(3);
  std::vector<std::int32_t> all(cells->size_local() + cells->num_ghosts());
  std::iota(all.begin(), all.end(), 0);
  m.segment = std::make_shared<mesh::MeshTags<std::int32_t>>(
      m.mesh, 3, std::vector<std::int32_t>(all), std::vector<std::int32_t>(all.size(), 1));
  return m;
}

/// Closed-form first Piola-Kirchhoff stress (diagonal) of F = diag(l), with
/// f0 = e1, s0 = e2, n0 = e3, from the strain energies written by hand.
Diagonal closed_form_stress(const std::string& law, const std::map<std::string, double>& k,
                            const Diagonal& l, double tension)
{
  const double J = l[0] * l[1] * l[2];
  const double I1 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
  const double I2 = l[0] * l[0] * l[1] * l[1] + l[1] * l[1] * l[2] * l[2] + l[0] * l[0] * l[2] * l[2];
  Diagonal P;
  for (int i = 0; i < 3; ++i)
  {
    const double li = l[i];
    const double dI1bar = std::pow(J, -2.0 / 3) * (2 * li - 2.0 / 3 * I1 / li);
    double p = k.at("kappa") * (J - 1) * J / li;
    if (law == "mooney-rivlin")
      p += k.at("c1") * dI1bar
           + k.at("c2") * std::pow(J, -4.0 / 3) * (2 * li * (I1 - li * li) - 4.0 / 3 * I2 / li);
    else if (law == "guccione")
    {
      const Diagonal e = {(l[0] * l[0] - 1) / 2, (l[1] * l[1] - 1) / 2, (l[2] * l[2] - 1) / 2};
      const double Q = k.at("bf") * e[0] * e[0] + k.at("bt") * (e[1] * e[1] + e[2] * e[2]);
      p += li * k.at("guccione_C") * std::exp(Q) * (i == 0 ? k.at("bf") : k.at("bt")) * e[i];
    }
    else
    {
      const double I1bar = std::pow(J, -2.0 / 3) * I1;
      p += k.at("a") / 2 * std::exp(k.at("b") * (I1bar - 3)) * dI1bar;
      const double I4 = li * li;
      const char* a = i == 0 ? "a_f" : "a_s";
      const char* b = i == 0 ? "b_f" : "b_s";
      if (i < 2 and I4 > 1)
        p += 2 * k.at(a) * li * (I4 - 1) * std::exp(k.at(b) * (I4 - 1) * (I4 - 1));
    }
    if (i == 0)
      p += li * tension;
    P[i] = p;
  }
  return P;
}

/// Mechanics parameters of a law, formulation and degree.
MechanicsParameters parameters_of(const std::string& law, const std::string& formulation,
                                  int degree)
{
  MechanicsParameters parameters = MechanicsParameters::from_config(Config());
  parameters.law = law;
  parameters.formulation = formulation;
  parameters.degree = degree;
  return parameters;
}

/// The displacement degree of a formulation (displacement: P1).
int degree_of(const std::string& formulation)
{
  return formulation == "taylor-hood" ? 2 : 1;
}

/// The displacement part of the problem's solution space.
std::shared_ptr<const fem::FunctionSpace> displacement_part(const MechanicsProblem& problem)
{
  return problem.mixed() ? problem.solution_space()->sub({0}) : problem.solution_space();
}

/// max |P_h - P| / |P| over the cells, P = diag(expected).
double stress_error(const MechanicsProblem& problem, const Diagonal& expected)
{
  const Diagonal& P = expected;
  const double scale = std::sqrt(P[0] * P[0] + P[1] * P[1] + P[2] * P[2]);
  const auto Ph = problem.first_piola_stress();
  const auto values = Ph->x()->array();
  double worst = 0;
  for (std::size_t c = 0; c < values.size() / 9; ++c)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        worst = std::max(worst, std::abs(values[9 * c + 3 * i + j] - (i == j ? P[i] : 0)) / scale);
  return max_over_ranks(worst);
}

/// u = fraction (F - I) X for F = diag(stretch).
std::function<xt::xarray<double>(const xt::xtensor<double, 2>&)>
homogeneous(const Diagonal& stretch, double fraction)
{
  return [stretch, fraction](const xt::xtensor<double, 2>& x) -> xt::xarray<double>
  {
    xt::xarray<double> v = xt::zeros<double>({std::size_t(3), x.shape(1)});
    for (std::size_t i = 0; i < x.shape(1); ++i)
      for (int k = 0; k < 3; ++k)
        v(k, i) = fraction * (stretch[k] - 1) * x(k, i);
    return v;
  };
}

/// Solves the cube with u = (F - I) X imposed on its whole boundary and
/// returns max |P_h - P| / |P| over the cells.
double homogeneous_stress_error(const MechanicsParameters& parameters, const Diagonal& stretch,
                                double tension, bool per_segment = false)
{
  const HeartModel cube = unit_cube();
  MechanicsProblem problem(cube, parameters);
  auto g = std::make_shared<fem::Function<double>>(problem.space());
  g->interpolate(homogeneous(stretch, 1));
  const auto facets = mesh::exterior_facet_indices(cube.mesh->topology());
  const auto W = displacement_part(problem);
  auto bc = std::make_shared<const fem::DirichletBC<double>>(
      g, fem::locate_dofs_topological({*W, *problem.space()}, 2, facets), W);
  problem.set_bcs({bc});
  // Newton starts inside from 90 % of the field: P2's mid-edge nodes left
  // farther behind the stretched boundary (at zero, or half-way) invert the
  // cells next to it.
  if (problem.mixed())
    problem.solution->sub(0).interpolate(homogeneous(stretch, 0.9));
  else
    problem.u->interpolate(homogeneous(stretch, 0.9));
  bc->set(problem.solution->x()->mutable_array());
  Loads loads = {0, 0, tension};
  if (per_segment) // the same tension, given for segment 1 (the cube's)
    loads = {0, 0, 0, std::vector<double>(18, 0.0)}, loads.segment_tension[0] = tension;
  apply_loads(problem, loads, 1);
  // Tolerances near round-off: the figure checked is the stress itself.
  NewtonSolver newton(problem, NewtonSettings{"mumps", 1e-15, 1e-9, 50});
  newton.solve(); // may stop at round-off short of rtol

  return stress_error(problem,
                      closed_form_stress(parameters.law, parameters.constants, stretch, tension));
}

HeartModel coarse_lv(double size_mm, double endo_deg = 70, double epi_deg = -70)
{
  Config c;
  c.set_text("geometry.kind", "lv");
  return build_heart_model(MPI_COMM_WORLD, GenericAnatomy::from_config(c), size_mm, endo_deg,
                           epi_deg);
}
} // namespace

class HomogeneousCube
    : public ::testing::TestWithParam<std::tuple<std::string, std::tuple<std::string, int>>>
{
};

// The mixed formulations with the penalty: p = kappa (J - 1) is in their
// pressure space for a homogeneous strain, and the stabilisation vanishes
// with grad p, so the stress is the displacement formulation's.
TEST_P(HomogeneousCube, StressMatchesTheClosedForm)
{
  const auto [law, discretisation] = GetParam();
  const auto [formulation, degree] = discretisation;
  const MechanicsParameters parameters = parameters_of(law, formulation, degree);
  const double l = 1.1;
  EXPECT_LT(homogeneous_stress_error(parameters, {l, 1 / std::sqrt(l), 1 / std::sqrt(l)}, 0), 1e-8)
      << "uniaxial";
  EXPECT_LT(homogeneous_stress_error(parameters, {l, l, 1 / (l * l)}, 0), 1e-8) << "equibiaxial";
  // Not isochoric: the volumetric penalty and the active tension too.
  EXPECT_LT(homogeneous_stress_error(parameters, {1.05, 1.02, 0.99}, 20 * kpa), 1e-8)
      << "triaxial";
  EXPECT_LT(homogeneous_stress_error(parameters, {1.05, 1.02, 0.99}, 20 * kpa, true), 1e-8)
      << "triaxial, tension given per segment";
}

INSTANTIATE_TEST_SUITE_P(
    EveryLawAndFormulation, HomogeneousCube,
    ::testing::Combine(::testing::Values("mooney-rivlin", "guccione", "holzapfel-ogden"),
                       ::testing::Values(std::tuple{"displacement", 1},
                                         std::tuple{"displacement", 2},
                                         std::tuple{"taylor-hood", 2},
                                         std::tuple{"p1p1-stabilised", 1})));

class IncompressibleCube : public ::testing::TestWithParam<std::tuple<std::string, std::string>>
{
};

// The incompressible mixed cube stretched along its fibres by l, on
// symmetry planes (u_x = 0 at x = 0, u_y at y = 0, u_z at z = 0) with
// u_x = l - 1 at x = 1 and the other faces free: J = 1 makes the lateral
// stretch 1/sqrt(l), and the free faces' zero traction fixes the pressure,
// P_22 = P_dev,22 + p / l_2 = 0, so P_11 = P_dev,11 - l_2 P_dev,22 / l, with
// P_dev the law's own stress (the closed forms above, without the penalty).
TEST_P(IncompressibleCube, UniaxialStretchIsTheClosedForm)
{
  const auto [law, formulation] = GetParam();
  const double l = 1.1, lateral = 1 / std::sqrt(l);
  const HeartModel cube = unit_cube();
  MechanicsParameters parameters = parameters_of(law, formulation, degree_of(formulation));
  parameters.incompressible = true;
  MechanicsProblem problem(cube, parameters);
  const auto W = displacement_part(problem);
  const auto held = [&](int k, double at, double value)
  {
    const auto facets = mesh::locate_entities_boundary(
        *cube.mesh, 2,
        [k, at](const xt::xtensor<double, 2>& x) -> xt::xtensor<bool, 1>
        { return xt::abs(xt::row(x, k) - at) < 1e-12; });
    auto Wk = W->sub({k});
    return std::make_shared<const fem::DirichletBC<double>>(
        value, fem::locate_dofs_topological(*Wk, 2, facets), Wk);
  };
  problem.set_bcs({held(0, 0, 0), held(1, 0, 0), held(2, 0, 0), held(0, 1, l - 1)});
  // From 90 % of the solution (in one step from rest the soft exponential
  // laws invert cells); the pressure starts at zero.
  problem.solution->sub(0).interpolate(homogeneous({l, lateral, lateral}, 0.9));
  const NewtonReport report
      = NewtonSolver(problem, NewtonSettings{"mumps", 1e-14, 1e-10, 50}).solve();
  ASSERT_TRUE(report.converged) << report.reason;

  const auto corner = value_at_node(*problem.u, {1, 1, 1});
  EXPECT_NEAR(corner[0], l - 1, 1e-10);
  EXPECT_NEAR(corner[1], lateral - 1, 1e-10) << "J = 1";
  EXPECT_NEAR(corner[2], lateral - 1, 1e-10) << "J = 1";
  std::map<std::string, double> deviatoric = parameters.constants;
  deviatoric["kappa"] = 0;
  const Diagonal P = closed_form_stress(law, deviatoric, {l, lateral, lateral}, 0);
  EXPECT_LT(stress_error(problem, {P[0] - lateral * P[1] / l, 0, 0}), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(EveryLawAndMixedFormulation, IncompressibleCube,
                         ::testing::Combine(::testing::Values("mooney-rivlin", "guccione",
                                                              "holzapfel-ogden"),
                                            ::testing::Values("taylor-hood", "p1p1-stabilised")));

class JacobianTaylorTest
    : public ::testing::TestWithParam<std::tuple<std::string, bool, std::string>>
{
};

// |R(u + e du) - R(u) - e J(u) du| must fall as e^2: the Newton matrix is the
// exact derivative of the residual, follower pressure, springs and (in a
// time step) the active fibre stress included.
TEST_P(JacobianTaylorTest, RemainderIsSecondOrder)
{
  const auto [law, dynamic, formulation] = GetParam();
  const HeartModel m = coarse_lv(9);
  MechanicsParameters parameters = parameters_of(law, formulation, degree_of(formulation));
  parameters.constants["epi_spring"] = 1e5;
  parameters.constants["epi_damping"] = 1e3;
  const auto smooth = [](double a, double b, double c)
  {
    return [=](auto&& x) -> xt::xarray<double>
    {
      xt::xarray<double> v = xt::zeros<double>({std::size_t(3), x.shape(1)});
      for (std::size_t i = 0; i < x.shape(1); ++i)
      {
        v(0, i) = a * std::sin(40 * x(1, i)) * x(2, i) + c * x(0, i);
        v(1, i) = b * std::cos(30 * x(0, i)) + a * x(2, i) + c * x(1, i);
        v(2, i) = c * x(0, i) * x(1, i) * 100 + c * x(2, i);
      }
      return v;
    };
  };
  // The time step of a beat: the previous displacement and velocity, and an
  // active law mid-contraction with the series element.
  ActiveLaw active(m, parameters.degree, {1.0, 200.0, 1 / 5e6, 0.02});
  for (auto [f, value] : {std::pair{active.activation, 20.0}, {active.sigma0, 120 * kpa},
                          {active.k0, 60 * kpa}, {active.kc, 30 * kpa}, {active.tauc, 40 * kpa},
                          {active.ec, -0.01}, {active.ec_rate, 0.5}})
    f->x()->set(value);
  MechanicsProblem problem(m, parameters, dynamic ? &active : nullptr);
  if (dynamic)
  {
    problem.u_prev->interpolate(smooth(0.0005, 0.0001, 0.08));
    problem.v_prev->interpolate(smooth(0.01, -0.02, 0.3));
    active.set_time_step(5e-3);
  }
  apply_loads(problem, {1.5 * kpa, 0, 10 * kpa}, 1);
  // A 10 % dilatation with a ripple of a few percent: large strains, and
  // every fibre and sheet in tension, away from the tension-only switch of
  // Holzapfel-Ogden where the residual is only once differentiable.
  // Taylor-Hood's pressure (Pa) varies too.
  const auto pressure = [](double a, double b)
  {
    return [=](auto&& x) -> xt::xarray<double>
    { return a + b * xt::row(x, 0) * xt::row(x, 1) * 1e4; };
  };
  fem::Function<double> direction(problem.solution_space());
  if (problem.mixed())
  {
    problem.solution->sub(0).interpolate(smooth(0.001, 0.0001, 0.1));
    problem.solution->sub(1).interpolate(pressure(-2 * kpa, 0.5 * kpa));
    direction.sub(0).interpolate(smooth(-0.01, 0.003, 0.02));
    direction.sub(1).interpolate(pressure(3 * kpa, -1 * kpa));
  }
  else
  {
    problem.u->interpolate(smooth(0.001, 0.0001, 0.1));
    direction.interpolate(smooth(-0.01, 0.003, 0.02));
  }

  const auto& V = *problem.solution_space();
  const int bs = V.dofmap()->index_map_bs();
  la::Vector<double> r0(V.dofmap()->index_map, bs), r(V.dofmap()->index_map, bs),
      jd(V.dofmap()->index_map, bs);
  problem.residual(r0);
  FormMatrix A = problem.jacobian_matrix();
  problem.jacobian(A);
  la::petsc::Vector d_petsc(la::petsc::create_vector_wrap(*direction.x()), false);
  la::petsc::Vector jd_petsc(la::petsc::create_vector_wrap(jd), false);
  MatMult(A.mat(), d_petsc.vec(), jd_petsc.vec());

  const auto solution = problem.solution->x();
  const std::vector<double> u0(solution->array().begin(), solution->array().end());
  std::vector<double> remainder;
  for (double eps : {1e-3, 5e-4, 2.5e-4})
  {
    auto u = solution->mutable_array();
    const auto d = direction.x()->array();
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = u0[i] + eps * d[i];
    problem.residual(r);
    auto rv = r.mutable_array();
    for (std::size_t i = 0; i < rv.size(); ++i)
      rv[i] -= r0.array()[i] + eps * jd.array()[i];
    remainder.push_back(la::norm(r));
  }
  for (std::size_t k = 1; k < remainder.size(); ++k)
    EXPECT_NEAR(std::log2(remainder[k - 1] / remainder[k]), 2.0, 0.1)
        << law << " " << dynamic << " " << formulation;
}

// Quasi-static, and a time step of the beat (inertia, viscosity, damping and
// the BCS fibre stress), for every formulation.
INSTANTIATE_TEST_SUITE_P(EveryLaw, JacobianTaylorTest,
                         ::testing::Combine(::testing::Values("mooney-rivlin", "guccione",
                                                              "holzapfel-ogden"),
                                            ::testing::Bool(), ::testing::Values("displacement")));
INSTANTIATE_TEST_SUITE_P(Mixed, JacobianTaylorTest,
                         ::testing::Combine(::testing::Values("mooney-rivlin", "guccione",
                                                              "holzapfel-ogden"),
                                            ::testing::Bool(),
                                            ::testing::Values("taylor-hood", "p1p1-stabilised")));

// FormMatrix's later assemblies add at the positions its second one
// recorded; PETSc's MatSetValues, which a fresh matrix's first assembly
// uses, searches for each entry. Both must give the same matrix, entry for
// entry, at another displacement, with Dirichlet rows, for unknowns in 3 x 3
// blocks and in none, and on 2 ranks with rows shared between processes.
TEST(FormMatrix, RecordedPositionsGiveTheMatrixOfPetscsOwnInsertion)
{
  const HeartModel m = coarse_lv(9);
  for (const std::string formulation : {"displacement", "p1p1-stabilised"})
  {
    MechanicsProblem problem(m, parameters_of("mooney-rivlin", formulation, 1));
    problem.set_bcs(base_condition(problem, "sliding"));
    apply_loads(problem, {1.5 * kpa, 0, 0}, 1);
    FormMatrix reused = problem.jacobian_matrix();
    for (int k = 0; k < 3; ++k)
    {
      // A displacement of a few percent of strain, another at each assembly.
      auto w = problem.solution->x()->mutable_array();
      for (std::size_t i = 0; i < w.size(); ++i)
        w[i] = 1e-4 * std::sin(0.7 * double(i) + k);
      problem.displacement_changed();
      problem.jacobian(reused);
    }
    FormMatrix fresh = problem.jacobian_matrix();
    problem.jacobian(fresh);
    double size, difference;
    MatNorm(fresh.mat(), NORM_FROBENIUS, &size);
    MatAXPY(fresh.mat(), -1, reused.mat(), SAME_NONZERO_PATTERN);
    MatNorm(fresh.mat(), NORM_FROBENIUS, &difference);
    EXPECT_GT(size, 0) << formulation;
    EXPECT_LE(difference, 1e-15 * size) << formulation;
  }
}

TEST(LvInflation, PressureVolumeCurveIsMonotoneSmoothAndStartsAtTheAnalyticVolume)
{
  const HeartModel m = coarse_lv(6);
  const GenericAnatomy g = GenericAnatomy::from_config(Config::load(std::nullopt, {"geometry.kind=lv"}));
  MechanicsProblem problem(m, MechanicsParameters::from_config(Config()));
  problem.set_bcs(base_condition(problem, "sliding"));
  NewtonSolver newton(problem, NewtonSettings::from_config(Config()));
  std::vector<double> volume = {measure_volumes(m, problem.u).lv_cavity};
  EXPECT_NEAR(volume[0] / (g.lv_cavity_volume() * 1e-9), 1, 0.02);
  ramp_loads(problem, newton, {2 * kpa, 0, 0}, 8, 1.0 / 64,
             [&](const ConvergedStep&) { volume.push_back(measure_volumes(m, problem.u).lv_cavity); });
  ASSERT_EQ(volume.size(), 9u);
  for (std::size_t k = 1; k < volume.size(); ++k)
    EXPECT_GT(volume[k], volume[k - 1]);
  // Smooth: the compliance dV/dp changes by less than 20 % from step to step.
  for (std::size_t k = 2; k < volume.size(); ++k)
  {
    const double d0 = volume[k - 1] - volume[k - 2], d1 = volume[k] - volume[k - 1];
    EXPECT_LT(std::abs(d1 - d0), 0.2 * d0);
  }
}

namespace
{
/// Vertical displacement (mm) of the LV endocardial apex at 2 kPa and an
/// active fibre tension (Pa), fibres from endo_deg to epi_deg.
double apex_displacement(double size_mm, int degree, double tension = 0, double endo_deg = 70,
                         double epi_deg = -70)
{
  const HeartModel m = coarse_lv(size_mm, endo_deg, epi_deg);
  MechanicsParameters p = MechanicsParameters::from_config(Config());
  p.formulation = "displacement"; // P1 and P2 of u alone
  p.degree = degree;
  MechanicsProblem problem(m, p);
  problem.set_bcs(base_condition(problem, "sliding"));
  NewtonSolver newton(problem, NewtonSettings::from_config(Config()));
  ramp_loads(problem, newton, {2 * kpa, 0, tension}, 4, 1.0 / 64, [](const ConvergedStep&) {});
  return value_at_node(*problem.u, lowest_point(m, tags::lv_endocardium))[2] * 1e3;
}
} // namespace

// A wall 1.5 cells thick (10 mm, 6.7 mm cells), fibres from +90 deg
// (longitudinal) through circumferential mid-wall to -90 deg, an active fibre
// tension of 20 kPa: refined, the longitudinal layers shorten the ventricle
// and the apex rises. The centroids of such cells lie in the circumferential
// mid-wall, and the same P1 mesh with one fibre per cell moves the apex the
// wrong way (measured -0.4 mm against +10.3 for P2 at 4 mm, the reference:
// +10.1 at 5 mm; P1 at 4 mm, still far from converged, +8.1). P2 with the
// fibres at its material points sees the longitudinal layers and moves it as
// the refined mesh does (+9.8 mm).
TEST(LvContraction, ThinWallWithFibresAtTheMaterialPointsMovesTheApexAsTheRefinedMesh)
{
  const double tension = 20 * kpa;
  const double refined = apex_displacement(4, 2, tension, 90, -90),
               coarse_p2 = apex_displacement(10.0 / 1.5, 2, tension, 90, -90),
               coarse_p1 = apex_displacement(10.0 / 1.5, 1, tension, 90, -90);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("apex displacement (mm): P2 at 4 mm %.3f; at 6.7 mm P2 %.3f, P1 %.3f\n", refined,
                coarse_p2, coarse_p1);
  EXPECT_GT(refined, 5);
  EXPECT_NEAR(coarse_p2, refined, 0.1 * refined);
  // What makes the test: this mesh's P1 with one fibre per cell misses it.
  EXPECT_LT(coarse_p1, 0.3 * refined);
}

namespace
{
/// The pressure (Pa) inside an incompressible Mooney-Rivlin sphere of radii
/// R_i < R_o whose cavity's radius is stretched by lambda_i. The radial
/// equilibrium gives P = int 2 (s_tt - s_rr) / r dr over the deformed wall,
/// with s_tt - s_rr = 2 (l^2 - l^-4) (c1 + c2 l^2), l = r / R and
/// R^3 = r^3 - r_i^3 + R_i^3 (Ogden, Non-linear elastic deformations, 5.3);
/// Simpson's rule.
double sphere_pressure(double lambda_i, double R_i, double R_o, double c1, double c2)
{
  const double r_i = lambda_i * R_i, shift = std::pow(r_i, 3) - std::pow(R_i, 3);
  const double r_o = std::cbrt(std::pow(R_o, 3) + shift);
  const auto integrand = [&](double r)
  {
    const double l = r / std::cbrt(r * r * r - shift), l2 = l * l;
    return 4 * (l2 - 1 / (l2 * l2)) * (c1 + c2 * l2) / r;
  };
  const int n = 2000;
  const double h = (r_o - r_i) / n;
  double sum = integrand(r_i) + integrand(r_o);
  for (int k = 1; k < n; ++k)
    sum += (k % 2 ? 4 : 2) * integrand(r_i + k * h);
  return sum * h / 3;
}

/// |P(lambda_i) / P - 1| for the shell of `size_mm` inflated to P, its
/// cavity's stretch taken from its volume: (V / V_0)^(1/3).
double sphere_pressure_error(const std::string& formulation, double size_mm)
{
  const double R_i = shell_inner_mm * 1e-3, R_o = shell_outer_mm * 1e-3, P = 3 * kpa;
  const HeartModel m = hemispherical_shell(size_mm);
  MechanicsParameters parameters
      = parameters_of("mooney-rivlin", formulation, degree_of(formulation));
  parameters.incompressible = true;
  // The base's in-plane springs only remove the rigid motions: at their
  // default they hold its rim back by 0.3 % of the pressure.
  parameters.constants["base_spring"] *= 1e-4;
  MechanicsProblem problem(m, parameters);
  problem.set_bcs(base_condition(problem, "sliding"));
  NewtonSolver newton(problem, NewtonSettings::from_config(Config()));
  const double v0 = measure_volumes(m, problem.u).lv_cavity;
  ramp_loads(problem, newton, {P, 0, 0}, 6, 1.0 / 64, [](const ConvergedStep&) {});
  const double lambda_i = std::cbrt(measure_volumes(m, problem.u).lv_cavity / v0);
  const auto& k = parameters.constants;
  return std::abs(sphere_pressure(lambda_i, R_i, R_o, k.at("c1"), k.at("c2")) / P - 1);
}
} // namespace

// A hemispherical shell sliding on its equatorial plane is half of a
// sphere: inflated to 3 kPa (below the closed form's limit pressure of 5.1
// kPa), its cavity's stretch has the closed form's pressure, to an error that
// falls at second order in the cell size (P1/P1's displacement, and both
// formulations' polyhedral surfaces). Measured: P1/P1
// 4.4e-2, 1.7e-2, 8.4e-3 at 6, 4 and 3 mm; Taylor-Hood 5.4e-3 and 2.3e-3 at 6
// and 4 mm. The displacement formulation is left out: its P1 locks (10 % at
// 3 mm) and its penalty is not the closed form's incompressibility.
class ThickSphere
    : public ::testing::TestWithParam<std::tuple<std::string, std::vector<double>, double>>
{
};

TEST_P(ThickSphere, InflationConvergesToTheClosedFormsPressureAtSecondOrder)
{
  const auto& [formulation, sizes, finest_error] = GetParam();
  std::vector<double> errors;
  for (const double h : sizes)
    errors.push_back(sphere_pressure_error(formulation, h));
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (std::size_t k = 1; k < sizes.size(); ++k)
  {
    const double order = std::log(errors[k - 1] / errors[k]) / std::log(sizes[k - 1] / sizes[k]);
    if (rank == 0)
      std::printf("%s: error %.3e at %.1f mm, %.3e at %.1f mm: order %.2f\n", formulation.c_str(),
                  errors[k - 1], sizes[k - 1], errors[k], sizes[k], order);
    EXPECT_GT(order, 1.8);
  }
  EXPECT_LT(errors.back(), finest_error);
}

// The bounds on the finest mesh's error: 1.2 and 1.7 times the measured.
INSTANTIATE_TEST_SUITE_P(
    MixedFormulations, ThickSphere,
    ::testing::Values(
        std::tuple{std::string("p1p1-stabilised"), std::vector<double>{6, 4, 3}, 0.01},
        std::tuple{std::string("taylor-hood"), std::vector<double>{6, 4}, 4e-3}));

namespace
{
/// The LV cavity (m^3) of the model inflated to 2 kPa with an active
/// tension of 5 kPa on a fixed base, with Newton's linear solver `linear`.
double inflated_lv_cavity(const HeartModel& m, const MechanicsParameters& parameters,
                          const std::string& linear)
{
  MechanicsProblem problem(m, parameters);
  problem.set_bcs(base_condition(problem, "fixed"));
  NewtonSettings settings = NewtonSettings::from_config(Config());
  settings.linear = linear;
  NewtonSolver newton(problem, settings);
  ramp_loads(problem, newton, {2 * kpa, 0, 5 * kpa}, 4, 1.0 / 64, [](const ConvergedStep&) {});
  return measure_volumes(m, problem.u).lv_cavity;
}
} // namespace

// The iterative linear solver (GMRES + GAMG with rigid-body modes) reaches
// the same inflated state as the direct one. Compressible (kappa = 20 kPa):
// for the default kappa, GAMG on P1 near-incompressibility does not converge.
TEST(LvInflation, GamgAndMumpsAgree)
{
  const HeartModel m = coarse_lv(6); // at 9 mm the coarse levels degenerate
  MechanicsParameters parameters = MechanicsParameters::from_config(Config());
  parameters.constants["kappa"] = 20 * kpa;
  EXPECT_NEAR(inflated_lv_cavity(m, parameters, "gamg")
                  / inflated_lv_cavity(m, parameters, "mumps"),
              1, 1e-8);
}

// With a pressure unknown the displacement block carries no volumetric
// stiffness, an elasticity operator GAMG handles: GMRES with the block
// preconditioner reaches MUMPS's inflated state at the default kappa =
// 1000 kPa, where GAMG on the displacement formulation does not converge.
TEST(LvInflation, BlockPreconditionedGmresAndMumpsAgreeForTheMixedFormulations)
{
  const HeartModel m = coarse_lv(6);
  for (const std::string formulation : {"p1p1-stabilised", "taylor-hood"})
  {
    const MechanicsParameters parameters
        = parameters_of("mooney-rivlin", formulation, degree_of(formulation));
    EXPECT_NEAR(inflated_lv_cavity(m, parameters, "gamg")
                    / inflated_lv_cavity(m, parameters, "mumps"),
                1, 1e-8)
        << formulation;
  }
}

// A Guccione LV with kappa = 1e4 C: P2 with the penalty inverts elements
// within the ten load steps of 2 kPa unless its increments are halved (27
// times on the command line at this size); the mixed formulations do not
// need to halve them. Incompressible, the wall keeps its volume exactly:
// the constraint tested by q = 1 (grad q = 0) is int J = int 1. With the
// penalty it changes by int p / kappa, a wall pressure of a few kPa over
// kappa = 8.8 MPa.
TEST(LvInflation, MixedFormulationsInflateANearlyIncompressibleGuccioneWallWithoutHalving)
{
  const HeartModel m = coarse_lv(9);
  const auto wall_volume_change = [&](const std::string& formulation, int degree,
                                      bool incompressible)
  {
    MechanicsParameters parameters = parameters_of("guccione", formulation, degree);
    parameters.incompressible = incompressible;
    parameters.constants["kappa"] = 1e4 * parameters.constants.at("guccione_C");
    MechanicsProblem problem(m, parameters);
    problem.set_bcs(base_condition(problem, "sliding"));
    NewtonSolver newton(problem, NewtonSettings::from_config(Config()));
    const double v0 = measure_volumes(m, problem.u).myocardium;
    ramp_loads(problem, newton, {2 * kpa, 0, 0}, 10, 1.0, [](const ConvergedStep&) {});
    return measure_volumes(m, problem.u).myocardium / v0 - 1;
  };
  EXPECT_THROW(wall_volume_change("displacement", 2, false), ComputationError);
  for (const std::string formulation : {"taylor-hood", "p1p1-stabilised"})
  {
    const double penalty = wall_volume_change(formulation, degree_of(formulation), false),
                 incompressible = wall_volume_change(formulation, degree_of(formulation), true);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      std::printf("%s: wall volume change, penalty %.3e, incompressible %.3e\n",
                  formulation.c_str(), penalty, incompressible);
    EXPECT_LT(std::abs(penalty), 1e-3) << formulation;
    EXPECT_LT(std::abs(incompressible), 1e-10) << formulation;
  }
}

namespace
{
/// Runs the active law on the undeformed cube (e_1D = 0) for n steps of
/// constant electrical input; returns (tau_c, k_c, e_c, sigma_1D) of a cell
/// at step n.
std::array<double, 4> active_law_run(double input, int n, double dt, double series_compliance,
                                     double tau0 = 0, double k_start = 0, double xi0 = 0)
{
  const HeartModel cube = unit_cube();
  MechanicsProblem problem(cube, MechanicsParameters::from_config(Config()));
  ActiveLaw law(cube, 1, {1.0, 200.0, series_compliance, xi0});
  law.activation->x()->set(input);
  law.sigma0->x()->set(700 * kpa);
  law.k0->x()->set(350 * kpa);
  law.tauc->x()->set(tau0);
  law.kc->x()->set(k_start);
  law.set_time_step(dt);
  for (int i = 0; i < n - 1; ++i)
    law.load(law.next(problem.u));
  // Step n, with the fibre stress its residual sees.
  const ActiveState last = law.next(problem.u);
  const double sigma = last.stress[0];
  law.load(last);
  return {law.tauc->x()->array()[0], law.kc->x()->array()[0], law.ec->x()->array()[0], sigma};
}
} // namespace

// Constant u > 0 and no contractile motion: the scheme's own closed form
// tau_n = sigma_0 (1 - (1 + u dt)^-n), converging at first order to
// sigma_0 (1 - exp(-u t)); k_c likewise with k_0.
TEST(ActiveLaw, ConstantInputBuildsUpStressAsTheClosedForm)
{
  const double u = 20, t = 0.1;
  for (int n : {20, 40})
  {
    const double dt = t / n;
    const auto [tau, k, ec, sigma] = active_law_run(u, n, dt, 0);
    const double discrete = 1 - std::pow(1 + u * dt, -n);
    EXPECT_NEAR(tau / (700 * kpa * discrete), 1, 1e-12);
    EXPECT_NEAR(k / (350 * kpa * discrete), 1, 1e-12);
    EXPECT_EQ(ec, 0);
    EXPECT_NEAR(sigma, tau, 1e-9); // no contractile motion: sigma_1D = tau_c
  }
  // xi_0 adds k_c xi_0 to the fibre stress.
  const auto [tau, k, ec, sigma] = active_law_run(u, 20, t / 20, 0, 0, 0, 0.05);
  EXPECT_NEAR(sigma / (tau + 0.05 * k), 1, 1e-12);
  const double exact = 700 * kpa * (1 - std::exp(-u * t));
  const double e20 = std::abs(active_law_run(u, 20, t / 20, 0)[0] - exact);
  const double e40 = std::abs(active_law_run(u, 40, t / 40, 0)[0] - exact);
  EXPECT_NEAR(e20 / e40, 2, 0.1); // first order in dt
}

// u < 0 relaxes: tau_n = tau_0 (1 + |u| dt)^-n, k_c likewise.
TEST(ActiveLaw, NegativeInputRelaxesAsTheClosedForm)
{
  const double u = -30, dt = 2e-3;
  const int n = 50;
  const auto [tau, k, ec, sigma] = active_law_run(u, n, dt, 0, 500 * kpa, 300 * kpa);
  const double decay = std::pow(1 - u * dt, -n);
  EXPECT_NEAR(tau / (500 * kpa * decay), 1, 1e-12);
  EXPECT_NEAR(k / (300 * kpa * decay), 1, 1e-12);
}

namespace
{
/// The law's state (tau_c, k_c, e_c, sigma_1D) of a cell after each of n
/// steps of dt, for a constant input u and the fibre strain e_1D(t) imposed
/// on the cube by the homogeneous stretch F = diag(sqrt(1 + 2 e_1D), 1, 1);
/// the contractile element starts at e_c = e_1D(0) moving at `ec_rate`.
std::vector<std::array<double, 4>> strained_law_run(const ActiveLawParameters& p, double input,
                                                    const std::function<double(double)>& e1D,
                                                    int n, double dt, double ec_rate = 0)
{
  const HeartModel cube = unit_cube();
  MechanicsProblem problem(cube, MechanicsParameters::from_config(Config()));
  ActiveLaw law(cube, 1, p);
  law.activation->x()->set(input);
  law.sigma0->x()->set(700 * kpa);
  law.k0->x()->set(350 * kpa);
  law.ec->x()->set(e1D(0));
  law.ec_rate->x()->set(ec_rate);
  law.set_time_step(dt);
  const StepRule backward_euler = TimeScheme("backward-euler", 0).rule(dt, 0);
  std::vector<std::array<double, 4>> out;
  for (int i = 1; i <= n; ++i)
  {
    const double stretch = std::sqrt(1 + 2 * e1D(i * dt));
    problem.u->interpolate(
        [stretch](auto&& x) -> xt::xarray<double>
        {
          xt::xarray<double> v = xt::zeros<double>({std::size_t(3), x.shape(1)});
          for (std::size_t j = 0; j < x.shape(1); ++j)
            v(0, j) = (stretch - 1) * x(0, j);
          return v;
        });
    ActiveState s = law.next(problem.u);
    // The rate of e_c that the next step freezes: backward Euler's, as the
    // beat's complete_step sets it.
    const auto ec_before = law.ec->x()->array();
    s.ec_rate = backward_euler.rate(s.ec, std::vector<double>(ec_before.begin(), ec_before.end()));
    out.push_back({s.tauc[0], s.kc[0], s.ec[0], s.stress[0]});
    law.load(s);
  }
  return out;
}
} // namespace

// No series element (e_c = e_1D) and a fibre shortening at a constant rate
// r < 0, constant u > 0: with lambda = alpha |r| + u and k_inf = k_0 u / lambda,
// by hand,
//   k_c   = k_inf (1 - exp(-lambda t)),
//   tau_c = (sigma_0 u + r k_inf) / lambda (1 - exp(-lambda t)) - r k_inf t exp(-lambda t),
// and sigma_1D = tau_c + mu r. The scheme (|de_c/dt| from the last step, the
// rest implicit, D = 1 + lambda dt) has the closed form
//   k_n = k_inf (1 - D^-n),  tau_n = (sigma_0 u + r k_inf) / lambda (1 - D^-n) - n dt r k_inf D^-(n+1).
TEST(ActiveLaw, ConstantShorteningRateWithoutSeriesElementIsTheClosedForm)
{
  // alpha = 5: alpha |r| is half of u (a signed rate would give a third).
  const double alpha = 5, mu = 200, u = 20, r = -2, t = 0.1;
  const double lambda = alpha * std::abs(r) + u, kinf = 350 * kpa * u / lambda;
  const double tau_inf = (700 * kpa * u + r * kinf) / lambda;
  double error[2];
  for (int k = 0; k < 2; ++k)
  {
    const int n = 50 << k;
    const double dt = t / n, D = 1 + lambda * dt;
    const auto steps = strained_law_run({alpha, mu, 0, 0}, u, [r](double s) { return r * s; },
                                        n, dt, r);
    for (int i = 1; i <= n; ++i)
    {
      const auto [tau, kc, ec, sigma] = steps[i - 1];
      const double decay = std::pow(D, -i);
      ASSERT_NEAR(kc / (kinf * (1 - decay)), 1, 1e-12) << i;
      ASSERT_NEAR(tau / (tau_inf * (1 - decay) - i * dt * r * kinf * decay / D), 1, 1e-12) << i;
      ASSERT_NEAR(ec, r * i * dt, 1e-14) << i;
      ASSERT_NEAR(sigma / (tau + mu * r), 1, 1e-12) << i;
    }
    const double exact = tau_inf * (1 - std::exp(-lambda * t)) - r * kinf * t * std::exp(-lambda * t);
    error[k] = std::abs(steps.back()[0] - exact);
  }
  EXPECT_NEAR(error[0] / error[1], 2, 0.1); // first order in dt
}

namespace
{
/// The Bestel-Clement-Sorine law (paper eq. 1) with the series element, integrated by classical
/// RK4 with step h: de_c/dt = (E_s (e_1D - e_c) - tau_c) / mu from
/// sigma_1D = E_s e_s = tau_c + mu de_c/dt; (tau_c, k_c, e_c, sigma_1D) every
/// `every` steps. `with_alpha` and `with_kc_rate` switch the alpha |de_c/dt|
/// and k_c de_c/dt terms, to show that they matter.
std::vector<std::array<double, 4>> reference_law(double alpha, double mu, double Es, double u,
                                                 const std::function<double(double)>& e1D,
                                                 double h, int steps, int every,
                                                 bool with_alpha = true, bool with_kc_rate = true)
{
  const double sigma0 = 700 * kpa, k0 = 350 * kpa;
  using State = std::array<double, 3>; // tau_c, k_c, e_c
  const auto rate = [&](double t, const State& y) -> State
  {
    const double ec_rate = (Es * (e1D(t) - y[2]) - y[0]) / mu;
    const double decay = (with_alpha ? alpha * std::abs(ec_rate) : 0) + std::abs(u);
    return {(with_kc_rate ? y[1] * ec_rate : 0) - decay * y[0] + sigma0 * std::max(u, 0.0),
            -decay * y[1] + k0 * std::max(u, 0.0), ec_rate};
  };
  const auto plus = [](const State& y, double a, const State& k) -> State
  { return {y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2]}; };
  State y = {0, 0, e1D(0)};
  std::vector<std::array<double, 4>> out;
  for (int i = 0; i < steps; ++i)
  {
    const double t = i * h;
    const State k1 = rate(t, y), k2 = rate(t + h / 2, plus(y, h / 2, k1)),
                k3 = rate(t + h / 2, plus(y, h / 2, k2)), k4 = rate(t + h, plus(y, h, k3));
    for (int j = 0; j < 3; ++j)
      y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if ((i + 1) % every == 0)
      out.push_back({y[0], y[1], y[2], Es * (e1D(t + h) - y[2])});
  }
  return out;
}

/// max over the steps of |a - b| in component c, over max |b|.
double relative_gap(const std::vector<std::array<double, 4>>& a,
                    const std::vector<std::array<double, 4>>& b, int c)
{
  double gap = 0, scale = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
  {
    gap = std::max(gap, std::abs(a[i][c] - b[i][c]));
    scale = std::max(scale, std::abs(b[i][c]));
  }
  return gap / scale;
}
} // namespace

// The series element (paper table 1: E_s = 5 MPa, alpha = 1, mu = 200 Pa s)
// under a fibre strain that shortens and lengthens, e_1D = -0.1 sin(2 pi t /
// 50 ms), constant u > 0: the contractile element moves both ways, so the
// alpha |de_c/dt| and k_c de_c/dt terms act with both signs. Against an
// independent RK4 integration of the law (1 us steps): first order in dt,
// sigma_1D = E_s (e_1D - e_c) at every step, and each of the two terms
// moves the solution by far more than the scheme's error.
TEST(ActiveLaw, SeriesElementUnderAnImposedFibreStrainFollowsTheLaw)
{
  const double alpha = 1, mu = 200, Es = 5e6, u = 20, t = 0.05;
  const auto e1D = [](double s) { return -0.1 * std::sin(2 * M_PI * s / 0.05); };
  const int fine = 50000; // RK4 steps of 1 us
  const auto reference = [&](int n, bool with_alpha = true, bool with_kc_rate = true)
  { return reference_law(alpha, mu, Es, u, e1D, t / fine, fine, fine / n, with_alpha, with_kc_rate); };
  double error[2][2];
  for (int k = 0; k < 2; ++k)
  {
    const int n = 100 << k;
    const auto steps = strained_law_run({alpha, mu, 1 / Es, 0}, u, e1D, n, t / n);
    for (int i = 1; i <= n; ++i)
      ASSERT_NEAR(steps[i - 1][3] / (Es * (e1D(i * t / n) - steps[i - 1][2])), 1, 1e-9) << i;
    error[k][0] = relative_gap(steps, reference(n), 0); // tau_c
    error[k][1] = relative_gap(steps, reference(n), 3); // sigma_1D
  }
  const double without_alpha = relative_gap(reference(200, false), reference(200), 3);
  const double without_kc_rate = relative_gap(reference(200, true, false), reference(200), 3);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("series element: tau_c error %.4g (dt 0.5 ms), %.4g (0.25 ms); sigma_1D error "
                "%.4g, %.4g; moved %.4g without alpha |de_c/dt|, %.4g without k_c de_c/dt\n",
                error[0][0], error[1][0], error[0][1], error[1][1], without_alpha, without_kc_rate);
  for (int c = 0; c < 2; ++c)
  {
    EXPECT_NEAR(error[0][c] / error[1][c], 2, 0.3) << c; // first order in dt
    EXPECT_LT(error[1][c], 0.005) << c;
  }
  EXPECT_GT(without_alpha, 10 * error[1][1]);
  EXPECT_GT(without_kc_rate, 10 * error[1][1]);
}

namespace
{
/// The net forces on the heart of the base springs (-K u over each base facet
/// of the reference configuration, u from the nodes) and of the LV pressure
/// (-p times the vector area of the deformed endocardium, normals out of the
/// myocardium into the cavity), both from the mesh geometry alone (N). P1.
std::array<std::array<double, 3>, 2> net_base_and_pressure_forces(const MechanicsProblem& problem,
                                                                   double pressure,
                                                                   double k_in_plane,
                                                                   double k_normal)
{
  const HeartModel& m = problem.model();
  const mesh::Topology& topology = m.mesh->topology();
  const auto f_to_c = topology.connectivity(2, 3);
  const auto c_to_f = topology.connectivity(3, 2);
  const auto x = m.mesh->geometry().x();
  const auto u = problem.u->x()->array();
  const auto& n = m.base_normal;
  const std::int32_t owned = topology.index_map(2)->size_local();
  const auto cross = [](const Diagonal& a, const Diagonal& b)
  {
    return Diagonal{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0]};
  };
  std::array<double, 6> sum = {0, 0, 0, 0, 0, 0};
  for (int tag : {tags::base, tags::lv_endocardium})
    for (std::int32_t f : m.boundary->find(tag))
    {
      if (f >= owned)
        continue;
      // Local facet i of a tetrahedron is opposite its local vertex i; the
      // P1 dofs and the geometry nodes of a cell are in the same local order.
      const std::int32_t c = f_to_c->links(f)[0];
      const auto facets = c_to_f->links(c);
      const int opposite = std::find(facets.begin(), facets.end(), f) - facets.begin();
      std::array<Diagonal, 4> X, U;
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
        {
          X[i][k] = x[3 * m.mesh->geometry().dofmap().links(c)[i] + k];
          U[i][k] = u[3 * problem.space()->dofmap()->cell_dofs(c)[i] + k];
        }
      std::vector<int> v;
      for (int i = 0; i < 4; ++i)
        if (i != opposite)
          v.push_back(i);
      const auto edge = [](const Diagonal& a, const Diagonal& b)
      { return Diagonal{b[0] - a[0], b[1] - a[1], b[2] - a[2]}; };
      if (tag == tags::base)
      {
        const Diagonal a = cross(edge(X[v[0]], X[v[1]]), edge(X[v[0]], X[v[2]]));
        const double area = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / 2;
        Diagonal mean;
        for (int k = 0; k < 3; ++k)
          mean[k] = (U[v[0]][k] + U[v[1]][k] + U[v[2]][k]) / 3;
        const double normal = mean[0] * n[0] + mean[1] * n[1] + mean[2] * n[2];
        for (int k = 0; k < 3; ++k)
          sum[k] -= area * (k_in_plane * (mean[k] - normal * n[k]) + k_normal * normal * n[k]);
      }
      else
      {
        std::array<Diagonal, 4> y;
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 3; ++k)
            y[i][k] = X[i][k] + U[i][k];
        Diagonal a = cross(edge(y[v[0]], y[v[1]]), edge(y[v[0]], y[v[2]]));
        const Diagonal inward = edge(y[v[0]], y[opposite]);
        const double sign = a[0] * inward[0] + a[1] * inward[1] + a[2] * inward[2] > 0 ? -1 : 1;
        for (int k = 0; k < 3; ++k)
          sum[3 + k] -= pressure * sign * a[k] / 2;
      }
    }
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), 6, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {Diagonal{sum[0], sum[1], sum[2]}, Diagonal{sum[3], sum[4], sum[5]}};
}
} // namespace

// Held by the Robin base springs alone (no epicardial springs, no Dirichlet
// condition), the inflated LV is in equilibrium only if the net spring force
// balances the net pressure force: a constant test function removes the
// internal stresses, so int_base K u dA = -p int_endo n da, and the vector
// area of the endocardium is that of the deformed cavity's opening.
TEST(LvInflation, RobinBaseSpringsBalanceTheNetPressureForce)
{
  const HeartModel m = coarse_lv(9);
  const double k_in_plane = 0.5e6, k_normal = 10e6, pressure = 2 * kpa; // Pa/m, Pa
  const Config config = Config::load(std::nullopt, {"boundary.base=robin",
                                                    "boundary.base_spring_kpa_per_mm=0.5",
                                                    "boundary.base_normal_spring_kpa_per_mm=10",
                                                    "boundary.epi_spring_kpa_per_mm=0"});
  MechanicsProblem problem(m, MechanicsParameters::from_config(config));
  problem.set_bcs(base_condition(problem, "robin"));
  ASSERT_TRUE(problem.bcs().empty());
  NewtonSolver newton(problem, NewtonSettings::from_config(Config()));
  ramp_loads(problem, newton, {pressure, 0, 0}, 4, 1.0 / 64, [](const ConvergedStep&) {});
  const auto [springs, pressure_force]
      = net_base_and_pressure_forces(problem, pressure, k_in_plane, k_normal);
  const double scale = std::hypot(pressure_force[0], pressure_force[1], pressure_force[2]);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("net forces (N): base springs %.6e %.6e %.6e, LV pressure %.6e %.6e %.6e\n",
                springs[0], springs[1], springs[2], pressure_force[0], pressure_force[1],
                pressure_force[2]);
  // The opening of a cup pushed from inside: towards the apex, about p times
  // the area of the unloaded basal ring (r = 25 sqrt(1 - (15/65)^2) mm: 3.7 N
  // at 2 kPa; the ring widens under the load).
  const double along = pressure_force[0] * m.base_normal[0] + pressure_force[1] * m.base_normal[1]
                       + pressure_force[2] * m.base_normal[2];
  EXPECT_LT(along, 0);
  const double ring_area = M_PI * std::pow(25e-3, 2) * (1 - std::pow(15.0 / 65, 2));
  EXPECT_NEAR(-along / (pressure * ring_area), 1, 0.25);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(springs[k] + pressure_force[k], 0, 1e-6 * scale) << "component " << k;
}
