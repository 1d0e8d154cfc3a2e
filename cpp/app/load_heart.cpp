#include "app/commands.h"
#include "io/heart_model_file.h"

namespace heart
{
HeartModel load_heart(const Config& config, const std::optional<std::filesystem::path>& mesh_file,
                      MPI_Comm comm)
{
  const double endo = config.real("fibres.endo_deg"), epi = config.real("fibres.epi_deg");
  if (mesh_file)
    return read_heart_model(comm, *mesh_file, endo, epi);
  return build_heart_model(comm, GenericAnatomy::from_config(config),
                           config.real("mesh.size_mm"), endo, epi);
}
} // namespace heart
