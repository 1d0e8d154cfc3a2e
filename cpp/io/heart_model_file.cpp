#include "io/heart_model_file.h"
#include "geometry/aha_segments.h"
#include "geometry/boundary_tags.h"
#include "geometry/fibres.h"
#include "io/errors.h"
#include "io/xdmf_document.h"

#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/mesh/utils.h>
#include <fmt/format.h>
#include <numeric>

namespace heart
{
using namespace dolfinx;

void write_heart_model(io::XDMFFile& file, const HeartModel& model)
{
  file.write_mesh(*model.mesh);
  const std::string geometry = "/Xdmf/Domain/Grid[@Name='mesh']/Geometry";
  model.mesh->topology_mutable().create_connectivity(2, 3);
  for (const auto& tags : {model.boundary, model.segment, model.layer, model.level})
    file.write_meshtags(*tags, geometry);
  for (const auto& f : {model.f0, model.s0, model.n0, model.depth})
    file.write_function(*f, 0.0);
}

namespace
{
/// Cell tags over every local cell, in cell order (as the rest of the code
/// expects), from tags read for some of them, each in [lowest, highest].
std::shared_ptr<mesh::MeshTags<std::int32_t>>
all_cells(const std::shared_ptr<mesh::Mesh>& mesh, const mesh::MeshTags<std::int32_t>& read,
          const std::string& name, const std::string& file, std::int32_t lowest,
          std::int32_t highest)
{
  for (std::int32_t v : read.values())
    if (v < lowest or v > highest)
      throw InputError(fmt::format("mesh file '{}': a cell's '{}' is {}, not one of {} to {}", file,
                                   name, v, lowest, highest));
  const auto map = mesh->topology().index_map(3);
  const std::int32_t n = map->size_local() + map->num_ghosts();
  std::vector<std::int32_t> values(n, -1), cells(n);
  std::iota(cells.begin(), cells.end(), 0);
  for (std::size_t i = 0; i < read.indices().size(); ++i)
    values[read.indices()[i]] = read.values()[i];
  if (std::find(values.begin(), values.end(), -1) != values.end())
    throw InputError(fmt::format("mesh file '{}': the tags '{}' do not cover every cell", file, name));
  auto tags = std::make_shared<mesh::MeshTags<std::int32_t>>(mesh, 3, std::move(cells),
                                                             std::move(values));
  tags->name = name;
  return tags;
}

} // namespace

HeartModel read_heart_model(MPI_Comm comm, const std::filesystem::path& path, double endo_deg,
                            double epi_deg)
{
  const std::string file = path.string();
  read_xdmf_document(path, "mesh file", "the mesh.xdmf written by `heart mesh`",
                     {"mesh", "boundary", "segment", "layer", "level"});
  HeartModel model;
  try
  {
    io::XDMFFile xdmf(comm, path, "r");
    model.mesh = std::make_shared<mesh::Mesh>(xdmf.read_mesh(
        fem::CoordinateElement(mesh::CellType::tetrahedron, 1), mesh::GhostMode::shared_facet,
        "mesh"));
    model.mesh->topology_mutable().create_connectivity(2, 3);
    model.boundary = std::make_shared<mesh::MeshTags<std::int32_t>>(
        xdmf.read_meshtags(model.mesh, "boundary"));
    model.boundary->name = "boundary";
    model.segment = all_cells(model.mesh, xdmf.read_meshtags(model.mesh, "segment"), "segment",
                              file, 1, rv_free_wall_segment);
    model.layer
        = all_cells(model.mesh, xdmf.read_meshtags(model.mesh, "layer"), "layer", file, endo_layer,
                    epi_layer);
    model.level
        = all_cells(model.mesh, xdmf.read_meshtags(model.mesh, "level"), "level", file, basal, apex);
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::exception& e)
  {
    throw InputError(fmt::format("cannot read mesh file '{}' (an XDMF file of `heart mesh`, "
                                 "with its .h5 file beside it): {}",
                                 file, e.what()));
  }
  find_base_plane(model);
  compute_fibres_by_segment(model, endo_deg, epi_deg);
  return model;
}
} // namespace heart
