#include "fitting/unloading.h"
#include "geometry/fibres.h"
#include "io/errors.h"
#include "io/units.h"
#include "mechanics/heart_beat.h"

#include <algorithm>
#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/la/Vector.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

namespace
{
/// The largest length of the owned nodes' 3-vectors in r (m), infinite if
/// one is not finite. Collective.
double largest(const la::Vector<double>& r)
{
  const auto a = r.array();
  const std::int32_t owned = r.map()->size_local();
  double most = 0;
  for (std::int32_t d = 0; d < owned; ++d)
  {
    const double length = std::hypot(a[3 * d], a[3 * d + 1], a[3 * d + 2]);
    most = std::isfinite(length) ? std::max(most, length) : INFINITY;
  }
  MPI_Allreduce(MPI_IN_PLACE, &most, 1, MPI_DOUBLE, MPI_MAX, r.map()->comm());
  return most;
}
} // namespace

Unloading unload(HeartModel& model, const Config& config)
{
  const int most_iterations = static_cast<int>(config.integer("fit.unload_iterations"));
  const double tolerance = config.real("fit.unload_tolerance_mm") * units::mm;
  const double endo = config.real("fibres.endo_deg"), epi = config.real("fibres.epi_deg");
  auto x = model.mesh->geometry().x();
  const std::vector<double> imaged(x.begin(), x.end());

  // The nodes' displacements as the dofs of a P1 space, one per node.
  const auto V = p1_vector_space(model.mesh);
  const std::vector<std::int32_t> node = p1_dof_nodes(*V);
  fem::Function<double> u(V);
  la::Vector<double> r(V->dofmap()->index_map, 3), r_last(r);

  Unloading report;
  double omega = 1;
  for (int k = 0;; ++k)
  {
    HeartBeat beat(model, config);
    try
    {
      beat.preload(config);
    }
    catch (const ComputationError& e)
    {
      throw ComputationError(fmt::format("unloading, iteration {}: the preload failed ({}); "
                                         "fit.unload_iterations = 0 keeps the fitted heart as "
                                         "the beat's reference",
                                         k + 1, e.what()));
    }
    u.interpolate(*beat.problem().u);
    u.x()->scatter_fwd();
    const auto u_values = u.x()->array();
    auto residual = r.mutable_array();
    for (std::size_t d = 0; d < node.size(); ++d)
      for (int i = 0; i < 3; ++i)
        residual[3 * d + i] = x[3 * node[d] + i] + u_values[3 * d + i] - imaged[3 * node[d] + i];
    const double misfit = largest(r);
    if (!std::isfinite(misfit))
      throw ComputationError(fmt::format("unloading, iteration {}: the preload's displacement is "
                                         "not finite",
                                         k + 1));
    report.misfit_mm.push_back(misfit / units::mm);
    if (misfit <= tolerance)
      break;
    if (k + 1 == most_iterations)
      throw ComputationError(fmt::format(
          "unloading: after {} iterations (fit.unload_iterations) the preloaded heart is still "
          "{:.3g} mm from the imaged one, more than fit.unload_tolerance_mm = {} (0 iterations "
          "keep the fitted heart as the beat's reference)",
          most_iterations, misfit / units::mm, tolerance / units::mm));
    // Aitken: the step along r that a secant through the last two
    // residuals says would zero it.
    if (k > 0)
    {
      la::Vector<double> change(r);
      std::ranges::transform(r.array(), r_last.array(), change.mutable_array().begin(), std::minus<>());
      // (No change, no secant: the relaxation stays.)
      if (const double squared = la::inner_product(change, change); squared > 0)
        omega = -omega * la::inner_product(r_last, change) / squared;
    }
    report.relaxation.push_back(omega);
    spdlog::info("unloading {}: the preloaded heart {:.3f} mm from the imaged one at most; "
                 "relaxation {:.2f}",
                 k + 1, misfit / units::mm, omega);
    for (std::size_t d = 0; d < node.size(); ++d)
      for (int i = 0; i < 3; ++i)
        x[3 * node[d] + i] -= omega * residual[3 * d + i];
    find_base_plane(model);
    compute_fibres_by_segment(model, endo, epi);
    std::ranges::copy(r.array(), r_last.mutable_array().begin());
  }
  spdlog::info("unloaded in {} iterations: the preloaded heart {:.3g} mm from the imaged one at most",
               report.misfit_mm.size(), report.misfit_mm.back());
  return report;
}
} // namespace heart
