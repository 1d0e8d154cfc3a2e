#pragma once
// The deformable model of the fit (paper section 4.4): the mesh as a linear
// elastic body (forms/deformable_model.py) whose surface nodes are pulled
// along their normals towards the image edges found on the slices they lie
// on (where the intensity passes from the wall's class to the blood's, or to
// what lies outside), advanced by Houbolt's scheme. The mesh keeps its topology, labels and
// quality; only its nodes move.
#include "geometry/heart_model.h"
#include "imaging/blood_pools.h"
#include "imaging/slice_edges.h"
#include "io/config.h"
#include <dolfinx/fem/Form.h>
#include <dolfinx/la/Vector.h>
#include <dolfinx/la/petsc.h>
#include <functional>
#include <optional>
#include <span>

namespace heart
{
struct DeformableFitOptions
{
  int iterations, track_iterations; ///< for the first phase, for each later one
  int iterations_per_stage;         ///< before the rest shape is reset to the current one
  double stiffness_kpa, track_stiffness_kpa; ///< for the first phase, for the later ones
  double poisson, track_poisson;             ///< for the first phase, for the later ones
  double edge_force_kpa_per_mm, inertia_kpa_per_mm2;
  double search_mm, slice_reach_mm, smoothing_mm, edge_window_mm;
  double lv_spread_mm; ///< the LV endocardium's pulls spread into its gaps (pull_spreading.h); 0: not
  bool image_edges;    ///< pulled to the images' edges; if not, by its point targets alone

  /// The [fit] keys.
  static DeformableFitOptions from_config(const Config& config);
};

/// A surface node pulled towards a point (mm), besides its edges.
struct PointTarget
{
  std::int32_t node;       ///< owned geometry node
  Vec3 target;             ///< mm
  double force_kpa_per_mm; ///< the pull per mm between the node and the point
};

/// One iteration's state: the surface nodes that found an edge and their
/// mean distance to it.
struct FitIteration
{
  int nodes_on_edges;
  double mean_edge_distance_mm;
};

class DeformableFit
{
public:
  /// The elastic model on the model's current mesh (its first rest shape).
  DeformableFit(HeartModel& model, const DeformableFitOptions& options);

  /// Moves the mesh's nodes towards the edges of `phase` in `iterations`,
  /// starting from where the last call left them. The rest shape is reset
  /// to the current shape every iterations_per_stage iterations and at the
  /// end, so that the elasticity resists each stage's change of shape, not
  /// the distance already travelled (from the placement, or from the phase
  /// before). An element turned inside out (against the first rest shape)
  /// is a ComputationError. `pools`' intensity classes tell the edges;
  /// the LV endocardium's on the short-axis slices are those of
  /// lv_cavity_image, where the pools are given (none in `pools.short_axis`:
  /// the slices' own). Collective.
  std::vector<FitIteration> fit(const CineExamination& exam, const BloodPools& pools, int phase,
                                int iterations);

  /// The points the nodes are pulled to in the next fits (replacing the
  /// last ones).
  void set_point_targets(std::vector<PointTarget> targets) { _targets = std::move(targets); }

  /// Points the nodes are pulled to besides, found anew from the mesh at the
  /// start of every stage of the next fits (none if empty).
  void set_stage_targets(std::function<std::vector<PointTarget>()> source)
  {
    _stage_source = std::move(source);
    _stage_targets.clear();
  }

  /// Young's modulus (kPa) and Poisson's ratio of the model from now on,
  /// at rest where it is.
  void set_elasticity(double kpa, double poisson);
  /// Young's modulus (kPa) from now on, Poisson's ratio kept.
  void set_stiffness(double kpa) { set_elasticity(kpa, _poisson->value[0]); }
  double stiffness_kpa() const;

  /// The mesh's nodes back at `positions` (earlier coordinates of the mesh
  /// geometry, as the placement left them), at rest there with Young's
  /// modulus `kpa`.
  void restart_from(std::span<const double> positions, double kpa);

  /// The space of the model's displacements (P1 vectors).
  std::shared_ptr<const dolfinx::fem::FunctionSpace> space() const { return _V; }

  /// u = the mesh's nodes now less `positions` (earlier coordinates of the
  /// mesh's geometry), m; u in space().
  void displacement_since(std::span<const double> positions, dolfinx::fem::Function<double>& u) const;

  /// Each slice's in-plane shift (mm): the translation in its plane that
  /// best brings its edges (least squares along the search directions) onto
  /// the surface nodes now on it, in the order of the short-axis then the
  /// long-axis slices. A slice whose images were taken in another
  /// breath-hold is displaced by it. Only the edges where the surface
  /// crosses the slice nearly square count; a slice without enough of them
  /// across both its directions has none (nullopt). The edges are fit()'s.
  /// Collective.
  std::vector<std::optional<Vec3>> slice_shifts(const CineExamination& exam,
                                                const BloodPools& pools, int phase) const;

private:
  /// The edges of one phase's images, smoothed by fit.smoothing_mm.
  struct PhaseEdges
  {
    std::vector<SliceEdges> slices; ///< the short-axis slices, then the long-axis ones
    /// The LV endocardium's, per short-axis slice (lv_cavity_image); empty
    /// without pools.
    std::vector<SliceEdges> lv_cavity;
  };
  PhaseEdges slice_edges(const CineExamination& exam, const BloodPools& pools, int phase) const;
  /// Calls visit(dof, surface, slice, direction, edge) for every node of a
  /// surface (its tag) and slice within reach, whose unit normal's part in
  /// the plane is at least `least_in_plane` long, where an edge is found
  /// `edge` mm along the in-plane `direction` from the node at reference + u.
  using EdgeVisitor = std::function<void(std::int32_t dof, int surface, std::size_t slice,
                                         const Vec3& direction, double edge)>;
  void for_each_edge(const PhaseEdges& edges, const IntensityMixture& classes,
                     double least_in_plane, const EdgeVisitor& visit) const;
  /// The image forces at the nodes reference + u; returns the iteration's
  /// figures.
  FitIteration image_forces(const PhaseEdges& edges, const IntensityMixture& classes);
  /// For the nodes of the LV endocardium without a pull of their own, the
  /// spread pull of those around them, from the sums `pull` (Pa) of
  /// `pulls` edges per node; nullopt elsewhere. Only the LV's: spread, the
  /// epicardium's pulls mix across the bend where the RV joins it, and the
  /// RV's thin wall, one blurred edge, rings from phase to phase.
  /// Collective.
  std::vector<std::optional<Vec3>> spread_into_gaps(const std::vector<Vec3>& pull,
                                                    const std::vector<int>& pulls) const;
  /// A node's place now (mm).
  Vec3 node_mm(std::int32_t dof) const;
  /// Moves the mesh's nodes to reference + u.
  void move_mesh();
  /// The current mesh as the rest shape: u = 0, the normals and the matrix
  /// assembled on it.
  void rereference();

  HeartModel& _model;
  DeformableFitOptions _options;
  std::shared_ptr<dolfinx::fem::FunctionSpace> _V;
  std::shared_ptr<dolfinx::fem::Function<double>> _u, _force, _history;
  std::shared_ptr<dolfinx::fem::Constant<double>> _stiffness; ///< Pa, in the bilinear form
  std::shared_ptr<dolfinx::fem::Constant<double>> _poisson;   ///< in the bilinear form
  std::vector<dolfinx::la::Vector<double>> _normals; ///< area-weighted, per surface tag - 1
  std::shared_ptr<dolfinx::fem::Form<double>> _a, _L;
  std::unique_ptr<dolfinx::la::petsc::Matrix> _A;
  std::unique_ptr<dolfinx::la::petsc::KrylovSolver> _solver;
  std::vector<double> _reference;      ///< node coordinates of the rest shape
  std::vector<double> _origin_volumes; ///< signed cell volumes of the first rest shape
  std::vector<std::int32_t> _node_of_dof; ///< geometry node of each (local) dof block
  std::vector<std::int32_t> _dof_of_node; ///< its inverse, for the point targets
  std::vector<PointTarget> _targets, _stage_targets;
  std::function<std::vector<PointTarget>()> _stage_source;
};
} // namespace heart
