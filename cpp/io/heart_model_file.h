#pragma once
// The heart model as XDMF (+HDF5): the mesh, the facet and cell tags, and the
// fibre fields, each a grid of its own, as `--mesh` reads them back (ParaView
// opens its view, see paraview_view.h).
#include "geometry/heart_model.h"
#include <dolfinx/io/XDMFFile.h>
#include <filesystem>

namespace heart
{
/// Writes the mesh, its tags and its fibres into an open file. Collective.
void write_heart_model(dolfinx::io::XDMFFile& file, const HeartModel& model);

/// Reads a file written by `heart mesh` (mesh and tags); the fibres are
/// computed again by the rule with the given angles. Collective. A missing or
/// unreadable file is an InputError.
HeartModel read_heart_model(MPI_Comm comm, const std::filesystem::path& path, double endo_deg,
                            double epi_deg);
} // namespace heart
