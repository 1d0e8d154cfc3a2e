#pragma once
// The heart model as XDMF (+HDF5) that ParaView opens: the mesh, the facet
// and cell tags, and the fibre fields.
#include "geometry/heart_model.h"
#include <filesystem>

namespace heart
{
/// Writes `path` (.xdmf) and its .h5 companion. Collective.
void write_heart_model(const HeartModel& model, const std::filesystem::path& path);
} // namespace heart
