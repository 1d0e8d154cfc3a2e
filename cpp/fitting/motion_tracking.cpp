#include "fitting/motion_tracking.h"
#include "geometry/surface_triangles.h"
#include "io/errors.h"
#include "io/units.h"

#include <algorithm>
#include <iterator>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The owned geometry nodes of the surfaces, sorted.
std::vector<std::int32_t> nodes_of(const HeartModel& model, const std::vector<HeartSurface>& surfaces)
{
  std::vector<std::int32_t> nodes;
  for (HeartSurface s : surfaces)
    std::ranges::copy(surface_nodes(model, s), std::back_inserter(nodes));
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

/// A phase whose fit turns elements inside out is fitted again from the
/// phase before with a model twice as stiff, at most this many times: the
/// soft tracking follows the wall's thickening, and a stiffer model the
/// occasional phase whose edges would fold it.
constexpr int stiffenings = 3;

/// Fits `phase` from the mesh's current shape (the phase before); returns
/// how many times stiffer than the current model it had to be. A
/// ComputationError if even the stiffest fit turns elements inside out.
/// Collective.
double fit_phase(DeformableFit& deform, const HeartModel& model, const CineExamination& exam,
                 const BloodPools& pools, int phase, int iterations)
{
  const auto x = model.mesh->geometry().x();
  const std::vector<double> before(x.begin(), x.end());
  const double stiffness = deform.stiffness_kpa();
  double factor = 1;
  for (int attempt = 0;; ++attempt)
  {
    try
    {
      deform.fit(exam, pools, phase, iterations);
      break;
    }
    catch (const ComputationError& e)
    {
      if (attempt == stiffenings)
      {
        deform.set_stiffness(stiffness);
        throw;
      }
      factor *= 2;
      spdlog::warn("{}; fitting it again from phase {} with a model {:g} times as stiff",
                   e.what(), phase - 1, factor);
      deform.restart_from(before, factor * stiffness);
    }
  }
  if (factor > 1)
    deform.set_stiffness(stiffness); // at rest where this phase left it
  return factor;
}

/// Every rank's values, concatenated on rank 0.
std::vector<double> gather_on_root(const std::vector<double>& mine, MPI_Comm comm)
{
  int ranks, rank;
  MPI_Comm_size(comm, &ranks);
  MPI_Comm_rank(comm, &rank);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(ranks), offsets(ranks, 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < ranks; ++r)
    offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(rank == 0 ? offsets.back() + counts.back() : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
              MPI_DOUBLE, 0, comm);
  return all;
}
} // namespace

TrackedMotion track_motion(DeformableFit& deform, HeartModel& model, const CineExamination& exam,
                           const BloodPools& pools, int iterations,
                           const std::vector<double>& phase_ms,
                           const std::vector<HeartSurface>& observed,
                           std::span<const double> reference, dolfinx::io::XDMFFile& motion,
                           const std::function<void(int phase)>& prepare,
                           const std::function<void(int phase)>& at_phase)
{
  auto x = model.mesh->geometry().x();
  const std::vector<double> first(x.begin(), x.end());
  const std::vector<std::int32_t> nodes = nodes_of(model, observed);
  fem::Function<double> u(deform.space());
  u.name = "displacement";

  TrackedMotion tracked;
  for (int phase = 0; phase < exam.phases(); ++phase)
  {
    const double t = phase_ms[phase];
    tracked.stiffening.push_back(1);
    if (phase > 0)
    {
      if (prepare)
        prepare(phase);
      tracked.stiffening.back() = fit_phase(deform, model, exam, pools, phase, iterations);
    }
    const Volumes& v = tracked.volumes.emplace_back(measure_volumes(model));
    // The displacement from the first phase, at every node.
    deform.displacement_since(first, u);
    motion.write_function(u, t * units::ms);

    // The observations: the changes from the first phase (where they are
    // zero by definition) of the volumes and of the surface nodes' places.
    if (phase > 0)
    {
      const Volumes& v0 = tracked.volumes.front();
      tracked.observations.volumes.push_back(
          {t, (v.lv_cavity - v0.lv_cavity) / units::ml, (v.rv_cavity - v0.rv_cavity) / units::ml});
      std::vector<double> rows; // per node: reference point, displacement (mm)
      for (std::int32_t n : nodes)
      {
        for (int i = 0; i < 3; ++i)
          rows.push_back(reference[3 * n + i] / units::mm);
        for (int i = 0; i < 3; ++i)
          rows.push_back((x[3 * n + i] - first[3 * n + i]) / units::mm);
      }
      const std::vector<double> all = gather_on_root(rows, model.mesh->comm());
      for (std::size_t r = 0; r < all.size(); r += 6)
        tracked.observations.displacements.push_back(
            {t, {all[r], all[r + 1], all[r + 2]}, {all[r + 3], all[r + 4], all[r + 5]}});
    }
    spdlog::info("phase {} ({:.0f} ms): LV cavity {:.1f} ml, RV cavity {:.1f} ml", phase, t,
                 v.lv_cavity / units::ml, v.rv_cavity / units::ml);
    if (at_phase)
      at_phase(phase);
  }
  deform.set_point_targets({});
  deform.set_stage_targets({});
  std::copy(first.begin(), first.end(), x.begin());
  return tracked;
}
} // namespace heart
