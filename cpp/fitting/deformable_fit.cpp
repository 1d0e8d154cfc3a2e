#include "fitting/deformable_fit.h"
#include "fitting/pull_spreading.h"
#include "geometry/boundary_tags.h"
#include "geometry/mesh_quality.h"
#include "geometry/surface_normals.h"
#include "imaging/lv_cavity_image.h"
#include "imaging/slice_edges.h"
#include "io/errors.h"
#include "io/units.h"
#include "mechanics/newton_solver.h"

#include <deformable_model.h>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

DeformableFitOptions DeformableFitOptions::from_config(const Config& config)
{
  return {static_cast<int>(config.integer("fit.iterations")),
          static_cast<int>(config.integer("fit.track_iterations")),
          static_cast<int>(config.integer("fit.iterations_per_stage")),
          config.real("fit.stiffness_kpa"),      config.real("fit.track_stiffness_kpa"),
          config.real("fit.poisson"),            config.real("fit.track_poisson"),
          config.real("fit.edge_force_kpa_per_mm"),
          config.real("fit.inertia_kpa_per_mm2"), config.real("fit.search_mm"),
          config.real("fit.slice_reach_mm"), config.real("fit.smoothing_mm"),
          config.real("fit.edge_window_mm"),     config.real("fit.lv_spread_mm"),
          config.string("fit.forces") == "images"};
}

namespace
{
/// The least in-plane part of a surface's unit normal for its nodes to
/// search a slice for edges: to pull them, and to find the slice's shift.
constexpr double pulls_in_plane = 0.5, shifts_in_plane = 0.9;
/// The fewest edges' worth along a slice's least determined direction for a
/// shift of that slice (DeformableFit::slice_shifts). On the shared
/// examination the apical short-axis slice's small LV gives 7-12 from round
/// to round and every other slice 20 or more: a bound between them, not at
/// the apical slice's, keeps its shift from coming and going with round-off.
constexpr double fewest_edges = 15;

std::shared_ptr<const fem::Constant<double>> constant(double value)
{
  return std::make_shared<const fem::Constant<double>>(value);
}
} // namespace

DeformableFit::DeformableFit(HeartModel& model, const DeformableFitOptions& options)
    : _model(model), _options(options)
{
  auto mesh = model.mesh;
  _V = std::make_shared<fem::FunctionSpace>(
      fem::create_functionspace(functionspace_form_deformable_model_a, "u", mesh));
  _u = std::make_shared<fem::Function<double>>(_V);
  _force = std::make_shared<fem::Function<double>>(_V);
  _history = std::make_shared<fem::Function<double>>(_V);
  // SI: Pa, and Pa / m^2 for rho / dt^2.
  _stiffness = std::make_shared<fem::Constant<double>>(options.stiffness_kpa * units::kpa);
  _poisson = std::make_shared<fem::Constant<double>>(options.poisson);
  const std::map<std::string, std::shared_ptr<const fem::Constant<double>>> constants
      = {{"stiffness", _stiffness},
         {"poisson", _poisson},
         {"inertia", constant(options.inertia_kpa_per_mm2 * units::kpa / (units::mm * units::mm))}};
  _a = std::make_shared<fem::Form<double>>(
      fem::create_form<double>(*form_deformable_model_a, {_V, _V}, {}, constants, {}));
  _L = std::make_shared<fem::Form<double>>(fem::create_form<double>(
      *form_deformable_model_L, {_V}, {{"force", _force}, {"history", _history}}, constants, {}));

  _A = std::make_unique<la::petsc::Matrix>(fem::petsc::create_matrix(*_a), false);
  _solver = std::make_unique<la::petsc::KrylovSolver>(mesh->comm());
  _solver->set_options_prefix("fit_");
  la::petsc::options::set("fit_ksp_type", "preonly");
  la::petsc::options::set("fit_pc_type", "lu");
  la::petsc::options::set("fit_pc_factor_mat_solver_type", "mumps");
  _solver->set_from_options();

  _origin_volumes = signed_cell_volumes(*mesh);
  _node_of_dof = p1_dof_nodes(*_V);
  _dof_of_node = p1_node_dofs(*_V);
  rereference();
}

void DeformableFit::restart_from(std::span<const double> positions, double kpa)
{
  auto x = _model.mesh->geometry().x();
  std::copy(positions.begin(), positions.end(), x.begin());
  _stiffness->value = {kpa * units::kpa};
  rereference();
}

void DeformableFit::set_elasticity(double kpa, double poisson)
{
  _stiffness->value = {kpa * units::kpa};
  _poisson->value = {poisson};
  rereference();
}

double DeformableFit::stiffness_kpa() const { return _stiffness->value[0] / units::kpa; }

void DeformableFit::rereference()
{
  const auto x = _model.mesh->geometry().x();
  _reference.assign(x.begin(), x.end());
  std::fill(_u->x()->mutable_array().begin(), _u->x()->mutable_array().end(), 0.0);
  _normals = nodal_area_normals(_model, _V);
  MatZeroEntries(_A->mat());
  fem::assemble_matrix(la::petsc::Matrix::set_block_fn(_A->mat(), ADD_VALUES), *_a, {});
  MatAssemblyBegin(_A->mat(), MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(_A->mat(), MAT_FINAL_ASSEMBLY);
  _solver->set_operator(_A->mat()); // a new factorisation at the next solve
}

void DeformableFit::displacement_since(std::span<const double> positions,
                                       fem::Function<double>& u) const
{
  const auto x = _model.mesh->geometry().x();
  auto values = u.x()->mutable_array();
  for (std::size_t d = 0; d < _node_of_dof.size(); ++d)
    for (int i = 0; i < 3; ++i)
      values[3 * d + i] = x[3 * _node_of_dof[d] + i] - positions[3 * _node_of_dof[d] + i];
}

void DeformableFit::for_each_edge(const PhaseEdges& edges,
                                  const IntensityMixture& classes, double least_in_plane,
                                  const EdgeVisitor& visit) const
{
  const std::int32_t owned = _V->dofmap()->index_map->size_local();
  // Along the solid's outward normal, an endocardium passes from the wall
  // into brighter blood; the epicardium from the wall into darker lung or
  // brighter fat, whichever is nearer.
  const double blood = classes.blood_threshold;
  const double dark = classes.dark_level();
  for (std::int32_t d = 0; d < owned; ++d)
  {
    const Vec3 x = node_mm(d);
    for (int t = 0; t < 3; ++t)
    {
      const auto n_values = _normals[t].array();
      const Vec3 area_normal = {n_values[3 * d], n_values[3 * d + 1], n_values[3 * d + 2]};
      if (norm(area_normal) == 0)
        continue;
      const Vec3 n = normalised(area_normal);
      for (std::size_t k = 0; k < edges.slices.size(); ++k)
      {
        const SliceEdges& e = t == tags::lv_endocardium - 1 && k < edges.lv_cavity.size()
                                  ? edges.lv_cavity[k]
                                  : edges.slices[k];
        const SliceGeometry& g = e.geometry();
        if (std::abs(g.pixel(x)[2]) > _options.slice_reach_mm)
          continue;
        // The search runs in the plane; a surface nearly parallel to the
        // plane has no edge across it there.
        const Vec3 in_plane = n - dot(n, g.normal) * g.normal;
        if (norm(in_plane) < least_in_plane)
          continue;
        const Vec3 direction = normalised(in_plane);
        std::optional<double> edge = e.crossing(x, direction, _options.search_mm, blood, true);
        bool rising = true;
        if (t == tags::epicardium - 1)
        {
          const auto lung = e.crossing(x, direction, _options.search_mm, dark, false);
          if (lung && (!edge || std::abs(*lung) < std::abs(*edge)))
            edge = lung, rising = false;
        }
        if (edge)
          visit(d, t + 1, k, direction,
                e.steepest(x, direction, *edge, _options.edge_window_mm, rising));
      }
    }
  }
}

Vec3 DeformableFit::node_mm(std::int32_t dof) const
{
  const auto u = _u->x()->array();
  const std::int32_t node = _node_of_dof[dof];
  Vec3 x;
  for (int i = 0; i < 3; ++i)
    x[i] = (_reference[3 * node + i] + u[3 * dof + i]) / units::mm;
  return x;
}

std::vector<std::optional<Vec3>> DeformableFit::spread_into_gaps(const std::vector<Vec3>& pull,
                                                                 const std::vector<int>& pulls) const
{
  const std::int32_t owned = _V->dofmap()->index_map->size_local();
  const auto n = _normals[tags::lv_endocardium - 1].array();
  std::vector<SurfacePull> found;
  std::vector<SurfacePoint> gaps;
  std::vector<std::int32_t> gap_dofs;
  for (std::int32_t d = 0; d < owned; ++d)
  {
    const Vec3 area_normal = {n[3 * d], n[3 * d + 1], n[3 * d + 2]};
    if (norm(area_normal) == 0)
      continue; // not on the LV endocardium
    const SurfacePoint point = {node_mm(d), normalised(area_normal)};
    if (pulls[d] > 0)
      found.push_back({point, (1.0 / pulls[d]) * pull[d]});
    else
      gaps.push_back(point), gap_dofs.push_back(d);
  }
  const auto spread = spread_pulls(found, gaps, _options.lv_spread_mm, _model.mesh->comm());
  std::vector<std::optional<Vec3>> at_dofs(pull.size());
  for (std::size_t g = 0; g < gaps.size(); ++g)
    at_dofs[gap_dofs[g]] = spread[g];
  return at_dofs;
}

FitIteration DeformableFit::image_forces(const PhaseEdges& edges,
                                         const IntensityMixture& classes)
{
  auto force = _force->x()->mutable_array();
  std::fill(force.begin(), force.end(), 0.0);
  const double k = _options.edge_force_kpa_per_mm * units::kpa; // Pa per mm of distance
  // Per node: the sum of its pulls and their number, and those of the LV
  // endocardium alone; each node takes the mean of its pulls.
  const std::size_t nodes = force.size() / 3;
  std::vector<Vec3> sum(nodes, Vec3{0, 0, 0}), lv_sum(sum);
  std::vector<int> count(nodes, 0), lv_count(count);
  double found[2] = {0, 0}; // nodes on an edge, sum of their distances (mm)
  for_each_edge(edges, classes, pulls_in_plane,
                [&](std::int32_t d, int surface, std::size_t, const Vec3& direction, double edge)
                {
                  const Vec3 pull = (k * edge) * direction;
                  sum[d] = sum[d] + pull, ++count[d];
                  if (surface == tags::lv_endocardium)
                    lv_sum[d] = lv_sum[d] + pull, ++lv_count[d];
                  found[0] += 1, found[1] += std::abs(edge);
                });
  if (_options.image_edges and _options.lv_spread_mm > 0)
  {
    const std::vector<std::optional<Vec3>> spread = spread_into_gaps(lv_sum, lv_count);
    for (std::size_t d = 0; d < nodes; ++d)
      if (spread[d])
        sum[d] = sum[d] + *spread[d], ++count[d];
  }
  for (const auto* targets : {&_targets, &_stage_targets})
    for (const PointTarget& p : *targets)
    {
      const std::int32_t d = _dof_of_node[p.node];
      sum[d] = sum[d] + (p.force_kpa_per_mm * units::kpa) * (p.target - node_mm(d));
      ++count[d];
    }
  for (std::size_t d = 0; d < nodes; ++d)
    for (int i = 0; i < 3 && count[d] > 0; ++i)
      force[3 * d + i] = sum[d][i] / count[d];
  _force->x()->scatter_fwd();
  MPI_Allreduce(MPI_IN_PLACE, found, 2, MPI_DOUBLE, MPI_SUM, _model.mesh->comm());
  return {static_cast<int>(found[0]), found[0] > 0 ? found[1] / found[0] : 0.0};
}

DeformableFit::PhaseEdges DeformableFit::slice_edges(const CineExamination& exam,
                                                     const BloodPools& pools, int phase) const
{
  PhaseEdges edges;
  for (const auto* slices : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& s : *slices)
      edges.slices.emplace_back(s, phase, _options.smoothing_mm);
  for (std::size_t k = 0; k < pools.short_axis.size(); ++k)
  {
    const SliceGeometry& g = exam.short_axis[k].geometry;
    edges.lv_cavity.emplace_back(g,
                                 lv_cavity_image(g, exam.short_axis[k].frames[phase],
                                                 pools.short_axis[k].labels[phase], pools.mixture),
                                 _options.smoothing_mm);
  }
  return edges;
}

std::vector<std::optional<Vec3>> DeformableFit::slice_shifts(const CineExamination& exam,
                                                             const BloodPools& pools,
                                                             int phase) const
{
  const PhaseEdges edges = slice_edges(exam, pools, phase);
  // Per slice, the normal equations of the translation t in its plane that
  // best explains the edge offsets: sum d d^T t = sum edge d.
  std::vector<double> sums(12 * edges.slices.size(), 0.0);
  // Only where the surface crosses the slice nearly square: where it slopes
  // through the slice's thickness (an apical cap, the base's rim), its edge
  // moves with the slope's partial volume as much as with a shift.
  for_each_edge(edges, pools.mixture, shifts_in_plane,
                [&](std::int32_t, int, std::size_t k, const Vec3& direction, double edge)
                {
                  double* m = &sums[12 * k];
                  for (int i = 0; i < 3; ++i)
                  {
                    for (int j = 0; j < 3; ++j)
                      m[3 * i + j] += direction[i] * direction[j];
                    m[9 + i] += edge * direction[i];
                  }
                });
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
                _model.mesh->comm());
  std::vector<std::optional<Vec3>> shifts;
  for (std::size_t k = 0; k < edges.slices.size(); ++k)
  {
    // In the plane's own basis: a 2 x 2 system; no edge, no shift.
    const SliceGeometry& g = edges.slices[k].geometry();
    const double* m = &sums[12 * k];
    const auto quadratic = [m](const Vec3& a, const Vec3& b)
    {
      double q = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          q += a[i] * m[3 * i + j] * b[j];
      return q;
    };
    const Vec3 rhs = {m[9], m[10], m[11]};
    const double a = quadratic(g.row, g.row), b = quadratic(g.row, g.column),
                 c = quadratic(g.column, g.column);
    const double det = a * c - b * b, r = dot(rhs, g.row), s = dot(rhs, g.column);
    // A shift needs edges across both of the plane's directions: along its
    // least determined one (the smaller eigenvalue of the 2 x 2 system, in
    // edges' worth) at least `fewest_edges` (an apical cap's few edges let
    // the shift wander by millimetres from round to round).
    const double weakest = 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    if (weakest >= fewest_edges)
      shifts.push_back(((c * r - b * s) / det) * g.row + ((a * s - b * r) / det) * g.column);
    else
      shifts.push_back(std::nullopt);
  }
  return shifts;
}

void DeformableFit::move_mesh()
{
  auto x = _model.mesh->geometry().x();
  const auto u = _u->x()->array();
  std::copy(_reference.begin(), _reference.end(), x.begin());
  for (std::size_t d = 0; d < _node_of_dof.size(); ++d)
    for (int i = 0; i < 3; ++i)
      x[3 * _node_of_dof[d] + i] += u[3 * d + i];
}

std::vector<FitIteration> DeformableFit::fit(const CineExamination& exam,
                                             const BloodPools& pools, int phase,
                                             int iterations)
{
  const PhaseEdges edges = _options.image_edges ? slice_edges(exam, pools, phase) : PhaseEdges{};

  // The forms are integrated on the rest shape.
  auto x = _model.mesh->geometry().x();
  std::copy(_reference.begin(), _reference.end(), x.begin());

  // Houbolt's history starts at rest where the last call ended.
  la::Vector<double>& u = *_u->x();
  std::vector<double> u1(u.array().begin(), u.array().end()), u2 = u1;
  la::Vector<double> b(_V->dofmap()->index_map, 3);
  la::petsc::Vector b_petsc(la::petsc::create_vector_wrap(b), false);
  la::petsc::Vector u_petsc(la::petsc::create_vector_wrap(u), false);
  std::vector<FitIteration> progress;
  for (int it = 0; it < iterations; ++it)
  {
    if (it > 0 && it % _options.iterations_per_stage == 0)
    {
      // A new stage: the rest shape is where the last one ended.
      move_mesh();
      rereference();
      std::fill(u1.begin(), u1.end(), 0.0);
      u2 = u1;
    }
    if (_stage_source && it % _options.iterations_per_stage == 0)
      _stage_targets = _stage_source(); // the mesh is where the stage starts
    progress.push_back(image_forces(edges, pools.mixture));
    auto h = _history->x()->mutable_array();
    const auto un = u.array();
    for (std::size_t i = 0; i < h.size(); ++i)
      h[i] = 5 * un[i] - 4 * u1[i] + u2[i];
    std::fill(b.mutable_array().begin(), b.mutable_array().end(), 0.0);
    fem::assemble_vector(b.mutable_array(), *_L);
    b.scatter_rev(std::plus<double>());
    u2 = u1;
    u1.assign(un.begin(), un.end());
    solve_checked(_solver->ksp(), b_petsc.vec(), u_petsc.vec(), "the deformable model");
    u.scatter_fwd();
    if (_options.image_edges && phase == 0 && (it % 10 == 0 || it + 1 == iterations))
      spdlog::info("  phase {} iteration {}: {} surface nodes on edges, {:.2f} mm from them",
                   phase, it, progress.back().nodes_on_edges,
                   progress.back().mean_edge_distance_mm);
  }
  move_mesh();
  rereference();

  if (const std::int64_t inverted = inverted_cells(*_model.mesh, _origin_volumes); inverted > 0)
    throw ComputationError(fmt::format(
        "the deformable fit of phase {} turned {} elements inside out; lower "
        "fit.edge_force_kpa_per_mm or raise fit.stiffness_kpa",
        phase, inverted));
  return progress;
}
} // namespace heart
