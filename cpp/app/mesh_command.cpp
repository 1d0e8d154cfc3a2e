#include "app/commands.h"
#include "app/summary_json.h"
#include "io/units.h"
#include "geometry/anatomy_volumes.h"
#include "geometry/cavity_volumes.h"
#include "geometry/fibre_angles.h"
#include "geometry/heart_model.h"
#include "geometry/mesh_quality.h"
#include "io/heart_model_file.h"
#include "io/result_directory.h"

#include <dolfinx/common/IndexMap.h>
#include <chrono>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
nlohmann::json cells_per_segment(const HeartModel& model)
{
  const std::int32_t owned = model.mesh->topology().index_map(3)->size_local();
  std::vector<std::int64_t> count(19, 0);
  for (std::int32_t c = 0; c < owned; ++c)
    ++count[model.segment->values()[c]];
  MPI_Allreduce(MPI_IN_PLACE, count.data(), count.size(), MPI_INT64_T, MPI_SUM,
                model.mesh->comm());
  nlohmann::json j;
  for (int s = 1; s <= 18; ++s)
    j[std::to_string(s)] = count[s];
  return j;
}
} // namespace

void run_mesh(const Config& config, const std::filesystem::path& out,
              MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const GenericAnatomy anatomy = GenericAnatomy::from_config(config);
  ResultDirectory results(comm, out);

  spdlog::info("meshing the {} anatomy (target edge {} mm)",
               config.string("geometry.kind"), config.real("mesh.size_mm"));
  const HeartModel model = build_heart_model(
      comm, anatomy, config.real("mesh.size_mm"),
      config.real("fibres.endo_deg"), config.real("fibres.epi_deg"));

  const QualityStatistics q = mesh_quality(*model.mesh);
  const Volumes v = measure_volumes(model);
  const LayerElevation e = mean_elevation_by_layer(model, anatomy);
  const AnatomyVolumes reference = anatomy_volumes(anatomy);
  using units::ml;
  constexpr double mm3 = units::mm * units::mm * units::mm;
  nlohmann::json summary = {
      {"kind", config.string("geometry.kind")},
      {"nodes", model.mesh->geometry().index_map()->size_global()},
      {"cells", model.mesh->topology().index_map(3)->size_global()},
      {"quality", quality_json(q)},
      {"segments", cells_per_segment(model)},
      {"aha_anchor_deg", anatomy.anchor_deg},
      {"volumes_ml", volumes_json(v)},
      // Closed forms where they exist (the LV cavity; the wall of kind lv),
      // otherwise the ellipsoids' regions integrated.
      {"reference_volumes_ml",
       {{"lv_cavity", anatomy.lv_cavity_volume() * mm3 / ml},
        {"rv_cavity", reference.rv_cavity * mm3 / ml},
        {"myocardium",
         (anatomy.biventricular() ? reference.wall : anatomy.lv_wall_volume()) * mm3 / ml}}},
      {"fibre_elevation_deg",
       {{"endo_mean", e.endo}, {"mid_mean", e.mid}, {"epi_mean", e.epi}}},
  };
  spdlog::info("{} nodes, {} cells; quality mean {:.3f} std {:.3f} min {:.3f}",
               summary["nodes"].get<std::int64_t>(),
               summary["cells"].get<std::int64_t>(), q.mean, q.std, q.min);
  spdlog::info("volumes: LV cavity {:.1f} ml, RV cavity {:.1f} ml, "
               "myocardium {:.1f} ml",
               v.lv_cavity / ml, v.rv_cavity / ml, v.myocardium / ml);

  {
    dolfinx::io::XDMFFile file(comm, results.file("mesh.xdmf", {"mesh.h5"}), "w");
    write_heart_model(file, model);
  }
  results.write_paraview_view("mesh.xdmf", "mesh_paraview.xdmf", "boundary_paraview.xdmf");
  results.commit(summary, start);
}
} // namespace heart
