#include "io/heart_model_file.h"
#include <dolfinx/io/XDMFFile.h>

namespace heart
{
void write_heart_model(const HeartModel& model, const std::filesystem::path& path)
{
  dolfinx::io::XDMFFile file(model.mesh->comm(), path, "w");
  file.write_mesh(*model.mesh);
  const std::string geometry = "/Xdmf/Domain/Grid[@Name='mesh']/Geometry";
  model.mesh->topology_mutable().create_connectivity(2, 3);
  for (const auto& tags : {model.boundary, model.segment, model.layer, model.level})
    file.write_meshtags(*tags, geometry);
  for (const auto& f : {model.f0, model.s0, model.n0, model.depth})
    file.write_function(*f, 0.0);
}
} // namespace heart
