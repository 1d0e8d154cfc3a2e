#pragma once
// A heart model as the plain data of a motion of one frame at rest, gathered
// on every rank, so that the synthesis (heart_shape, heart_frame) can image
// the model itself: the fit rasterises its placed model to register it.
#include "geometry/heart_model.h"
#include "io/mesh_motion_file.h"

namespace heart
{
/// The nodes (mm), cells, segments and tagged boundary facets of `model`,
/// the nodes in the mesh's input order, the cells and facets in the order
/// of their nodes, whatever the partition; one frame of zero displacement.
/// Needs the facet-to-cell connectivity. Collective.
MeshMotion model_motion(const HeartModel& model);
} // namespace heart
