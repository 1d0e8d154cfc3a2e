#pragma once
// ParaView views of the XDMF files written by DOLFINx's XDMFFile.
//
// XDMFFile writes the mesh, each set of tags and each function as a grid of
// its own, so that ParaView shows one coincident dataset per field. A view is
// a small XDMF file beside it that references the same HDF5 data (nothing is
// copied) and has one grid per time with every field and cell tag on it:
// one dataset per frame. The original file stays as it is, for the commands
// that read it back.
#include <filesystem>
#include <optional>

namespace heart
{
/// Writes `view` from `source` (serial; call it on one rank, after the
/// XDMFFile is closed). Each frame is a time of the functions written more
/// than once (a single frame if there are none) and carries those functions
/// at that time, the functions written once (such as the fibres) and the
/// tags on the cells. Tags on facets cannot share the cell dataset: where
/// `facet_view` is given, they go there, on the facets with the mesh's points.
/// A source that is not a mesh with fields of XDMFFile is a runtime_error.
void write_paraview_view(const std::filesystem::path& source, const std::filesystem::path& view,
                         const std::optional<std::filesystem::path>& facet_view = std::nullopt);
} // namespace heart
