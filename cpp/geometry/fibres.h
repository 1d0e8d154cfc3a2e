#pragma once
// The rule-based fibre field of forms/fibres.py on a labelled heart mesh.
#include "geometry/heart_model.h"
#include "geometry/material_points.h"
#include <vector>

namespace heart
{
/// Fills model.f0, s0, n0 and depth (at the cells' centroids) and
/// model.fibre_rule from the two transmural Laplace fields of model.boundary,
/// about the long axis model.base_normal (apex to base), which must be set.
/// `in_rv_wall[c]` is 1 for the local cells of the RV free wall.
void compute_fibres(HeartModel& model, const std::vector<std::int32_t>& in_rv_wall,
                    double endo_deg, double epi_deg);

/// compute_fibres with the RV free wall read from model.segment (segment 18),
/// for a model whose labels exist already (read from a file, or mapped).
void compute_fibres_by_segment(HeartModel& model, double endo_deg, double epi_deg);

/// The fibre frame at material points.
struct PointFibres
{
  std::shared_ptr<dolfinx::fem::Function<double>> f0, s0, n0;
};

/// The model's fibres at `points`: its rule evaluated there (the transmural
/// depth and its frame at each point), or, for a model without a rule, the
/// fibres of each cell at all its points.
PointFibres fibres_at(const HeartModel& model, const MaterialPoints& points);

/// Layer of a transmural depth in [0, 1]: thirds of the wall.
inline Layer transmural_layer(double depth)
{
  return depth < 1.0 / 3 ? endo_layer : (depth < 2.0 / 3 ? mid_layer : epi_layer);
}
} // namespace heart
