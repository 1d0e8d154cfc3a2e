#include "app/commands.h"
#include "app/summary_json.h"
#include "io/units.h"
#include "geometry/boundary_tags.h"
#include "geometry/cavity_volumes.h"
#include "geometry/landmarks.h"
#include "io/heart_model_file.h"
#include "io/result_directory.h"
#include "mechanics/load_stepping.h"

#include <chrono>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/utils.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

namespace
{
nlohmann::json mm(const std::array<double, 3>& x)
{
  return {x[0] / units::mm, x[1] / units::mm, x[2] / units::mm};
}
} // namespace

void run_inflate(const Config& config, const std::optional<std::filesystem::path>& mesh_file,
                 const std::filesystem::path& out, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const MechanicsParameters parameters = MechanicsParameters::from_config(config);
  const NewtonSettings settings = NewtonSettings::from_config(config);
  const HeartModel model = load_heart(config, mesh_file, comm);
  ResultDirectory results(comm, out);

  MechanicsProblem problem(model, parameters);
  problem.set_bcs(base_condition(problem, config.string("boundary.base")));
  NewtonSolver newton(problem, settings);
  const std::int64_t dofs = unknowns(*problem.solution_space());
  spdlog::info("inflating: {} law, {} of degree {}, {} dofs, base {}", parameters.law,
               parameters.formulation, parameters.degree, dofs, config.string("boundary.base"));

  // Output: displacement frames on P1 (XDMF needs the mesh's own degree).
  fem::Function<double> u_out(p1_vector_space(model.mesh));
  u_out.name = "displacement";
  io::XDMFFile motion(comm, results.file("displacement.xdmf", {"displacement.h5"}), "w");
  write_heart_model(motion, model);
  u_out.interpolate(*problem.u);
  motion.write_function(u_out, 0.0);

  using units::kpa, units::ml;
  const CavityVolumes volumes(model, problem.u);
  const Volumes v0 = volumes.measure();
  nlohmann::json steps = nlohmann::json::array();
  std::ostringstream csv;
  csv << "step,load_factor,lv_pressure_kpa,rv_pressure_kpa,lv_volume_ml,rv_volume_ml,"
         "newton_iterations\n";
  const auto record = [&](int step, double s, const Loads& loads, const Volumes& v, int iterations)
  {
    csv << step << "," << s << "," << loads.lv_pressure / kpa << "," << loads.rv_pressure / kpa
        << "," << v.lv_cavity / ml << "," << v.rv_cavity / ml << "," << iterations << "\n";
    steps.push_back({{"lv_pressure_kpa", loads.lv_pressure / kpa},
                     {"rv_pressure_kpa", loads.rv_pressure / kpa},
                     {"lv_volume_ml", v.lv_cavity / ml},
                     {"rv_volume_ml", v.rv_cavity / ml},
                     {"newton_iterations", iterations}});
  };
  record(0, 0, {}, v0, 0);

  Loads target = {config.real("load.lv_pressure_kpa") * kpa,
                  config.real("load.rv_pressure_kpa") * kpa,
                  config.real("active.tension_kpa") * kpa};
  for (double t : config.numbers("active.segment_tension_kpa"))
    target.segment_tension.push_back(t * kpa);
  int step = 0;
  ramp_loads(problem, newton, target, config.integer("load.steps"),
             config.real("solver.min_step_fraction"),
             [&](const ConvergedStep& s)
             {
               const Volumes v = volumes.measure();
               record(++step, s.load_factor, s.loads, v, s.newton_iterations);
               spdlog::info("step {}: LV {:.3f} kPa, RV {:.3f} kPa -> LV {:.2f} ml, RV {:.2f} ml "
                            "({} Newton iterations)",
                            step, s.loads.lv_pressure / kpa, s.loads.rv_pressure / kpa,
                            v.lv_cavity / ml, v.rv_cavity / ml, s.newton_iterations);
               u_out.interpolate(*problem.u);
               motion.write_function(u_out, step);
             });
  motion.close();
  results.write_paraview_view("displacement.xdmf", "displacement_paraview.xdmf");

  const auto endo_apex = lowest_point(model, tags::lv_endocardium);
  const auto epi_apex = lowest_point(model, tags::epicardium);
  const auto moved = [&](const std::array<double, 3>& x)
  {
    const auto d = value_at_node(*problem.u, x);
    return std::array<double, 3>{x[0] + d[0], x[1] + d[1], x[2] + d[2]};
  };
  nlohmann::json summary = {
      {"law", parameters.law},
      {"degree", parameters.degree},
      {"formulation", parameters.formulation},
      {"dofs", dofs},
      {"steps", steps},
      {"apex",
       {{"endo_reference_mm", mm(endo_apex)},
        {"endo_deformed_mm", mm(moved(endo_apex))},
        {"epi_reference_mm", mm(epi_apex)},
        {"epi_deformed_mm", mm(moved(epi_apex))}}},
  };
  if (!mesh_file) // the unloaded cavity against the closed form it meshes
    summary["lv_volume_closed_form_ml"]
        = GenericAnatomy::from_config(config).lv_cavity_volume() * units::mm * units::mm * units::mm
          / ml;
  results.write_text("pv.csv", csv.str());
  results.commit(summary, start);
}
} // namespace heart
