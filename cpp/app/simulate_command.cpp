#include "app/commands.h"
#include "app/summary_json.h"
#include "io/units.h"
#include "geometry/boundary_tags.h"
#include "geometry/ejection_fraction.h"
#include "geometry/landmarks.h"
#include "io/heart_model_file.h"
#include "io/result_directory.h"
#include "mechanics/heart_beat.h"

#include <chrono>
#include <cmath>
#include <dolfinx/fem/utils.h>
#include <spdlog/spdlog.h>

namespace heart
{
using namespace dolfinx;

namespace
{
using units::kpa, units::ml;

/// Figures of one ventricle over the last beat.
nlohmann::json ventricle_summary(const std::vector<std::array<CavityState, 2>>& beat, int c,
                                 double dt, bool has_artery)
{
  double peak = -1e300, ar_min = 1e300, ar_max = -1e300;
  std::vector<double> volume;
  std::map<Phase, double> duration;
  for (const auto& cavities : beat)
  {
    const CavityState& v = cavities[c];
    volume.push_back(v.volume);
    peak = std::max(peak, v.pressure);
    ar_min = std::min(ar_min, v.arterial_pressure);
    ar_max = std::max(ar_max, v.arterial_pressure);
    duration[v.phase] += dt;
  }
  nlohmann::json phases;
  for (Phase p : {Phase::isovolumetric_contraction, Phase::ejection,
                  Phase::isovolumetric_relaxation, Phase::filling})
    phases[phase_name(p)] = duration[p] / units::ms;
  const EjectionFraction ef = EjectionFraction::of(volume);
  nlohmann::json summary = {{"edv_ml", ef.edv / ml},
                            {"esv_ml", ef.esv / ml},
                            {"sv_ml", (ef.edv - ef.esv) / ml},
                            {"ef_percent", ef.percent()},
                            {"peak_pressure_kpa", peak / kpa},
                            {"phase_ms", phases}};
  if (has_artery)
    summary["arterial_pressure_kpa"] = {{"min", ar_min / kpa}, {"max", ar_max / kpa}};
  return summary;
}

/// The largest displacement magnitude of the LV endocardial and the
/// epicardial apex (lowest along the long axis) over the states shown.
class ApexMotion
{
public:
  ApexMotion(const HeartModel& model, const fem::FunctionSpace& V)
      : _bs(V.dofmap()->index_map_bs()), _comm(model.mesh->comm())
  {
    for (int k = 0; k < 2; ++k)
      _dof[k] = owned_dof_at(
          V, lowest_point(model, k == 0 ? tags::lv_endocardium : tags::epicardium));
  }

  void record(const BeatState& state)
  {
    for (int k = 0; k < 2; ++k)
      if (_dof[k] >= 0)
      {
        const double* u = &state.u[_bs * _dof[k]];
        _largest[k] = std::max(_largest[k], std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
      }
  }

  /// {"endo", "epi"} in mm. Collective.
  nlohmann::json summary() const
  {
    double largest[2];
    MPI_Allreduce(_largest, largest, 2, MPI_DOUBLE, MPI_MAX, _comm);
    return {{"endo", largest[0] / units::mm}, {"epi", largest[1] / units::mm}};
  }

private:
  int _bs;
  MPI_Comm _comm;
  std::int32_t _dof[2];
  double _largest[2] = {0, 0};
};

/// A pressure for the CSV: empty where there is no artery.
std::string kpa_field(double p) { return std::isfinite(p) ? fmt::format("{}", p / kpa) : ""; }
} // namespace

void run_simulate(const Config& config, const std::optional<std::filesystem::path>& mesh_file,
                  const std::filesystem::path& out, MPI_Comm comm)
{
  const auto start = std::chrono::steady_clock::now();
  const int steps_per_beat = heart::steps_per_beat(config);
  const HeartModel model = load_heart(config, mesh_file, comm);
  ResultDirectory results(comm, out);
  HeartBeat beat(model, config);
  spdlog::info("preloading to the end-diastolic pressures");
  BeatState state = beat.preload(config);
  // The cavities at the start of the first beat (after the preload).
  const nlohmann::json preload_ml
      = {{"lv", state.cavity[0].volume / ml}, {"rv", state.cavity[1].volume / ml}};

  const double dt = config.real("time.dt_ms") * units::ms;
  const int beats = config.integer("time.beats"), every = config.integer("output.every");
  const int halvings = config.integer("time.max_halvings");

  fem::Function<double> u_out(p1_vector_space(model.mesh));
  u_out.name = "displacement";
  io::XDMFFile motion(comm, results.file("motion.xdmf", {"motion.h5"}), "w");
  write_heart_model(motion, model);

  std::ostringstream csv;
  csv.precision(10); // enough for time-step studies at sub-millisecond steps
  csv << "t_s,v_lv_ml,v_rv_ml,p_lv_kpa,p_rv_kpa,p_ar_sys_kpa,p_ar_pul_kpa,q_lv_ml_per_s,"
         "q_rv_ml_per_s,phase_lv,phase_rv\n";
  std::vector<std::array<CavityState, 2>> last_beat;
  ApexMotion apex(model, *beat.problem().space());
  std::int64_t newton = 0;
  double output_time = 0;
  const auto steps_start = std::chrono::steady_clock::now();
  for (int n = 1; n <= beats * steps_per_beat; ++n)
  {
    state = beat.advance_adaptively(state, dt, halvings);
    newton += state.newton_iterations;
    const auto& [lv, rv] = state.cavity;
    csv << state.t << "," << lv.volume / ml << "," << rv.volume / ml << "," << lv.pressure / kpa
        << "," << rv.pressure / kpa << "," << kpa_field(lv.arterial_pressure) << ","
        << kpa_field(rv.arterial_pressure) << "," << lv.outflow / ml << "," << rv.outflow / ml
        << "," << phase_name(lv.phase) << "," << phase_name(rv.phase) << "\n";
    if ((n - 1) / steps_per_beat == beats - 1)
    {
      last_beat.push_back(state.cavity);
      apex.record(state);
    }
    spdlog::info("t {:.3f} s  LV {} {:.1f} ml {:.2f} kPa  RV {} {:.1f} ml {:.2f} kPa  ({} Newton)",
                 state.t, phase_name(lv.phase), lv.volume / ml, lv.pressure / kpa,
                 phase_name(rv.phase), rv.volume / ml, rv.pressure / kpa, state.newton_iterations);
    if (n % every == 0)
    {
      const auto t0 = std::chrono::steady_clock::now();
      beat.show(state);
      u_out.interpolate(*beat.problem().u);
      motion.write_function(u_out, state.t);
      const ActiveLaw& law = beat.active_law();
      motion.write_function(*law.per_cell(*law.stress, "fibre_stress"), state.t);
      motion.write_function(*law.per_cell(*law.activation, "electrical_input"), state.t);
      output_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  motion.close();
  results.write_paraview_view("motion.xdmf", "motion_paraview.xdmf");
  const double steps_time
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - steps_start).count();

  const bool artery = !beat.prescribed_pressures();
  const BeatTimings& split = beat.timings();
  const std::int64_t dofs = unknowns(*beat.problem().solution_space());
  nlohmann::json summary = {
      {"formulation", config.string("mechanics.formulation")},
      {"time_scheme", beat.scheme().name()},
      {"nodes", beat.problem().space()->mesh()->geometry().index_map()->size_global()},
      {"dofs", dofs},
      {"steps", beats * steps_per_beat},
      {"newton_iterations", newton},
      {"factorisations", split.factorisations},
      {"preload_volumes_ml", preload_ml},
      {"lv", ventricle_summary(last_beat, 0, dt, artery)},
      {"apex_displacement_mm", apex.summary()},
      {"time_split_s",
       {{"time_steps", steps_time},
        {"assembly", split.assembly},
        {"linear_solve", split.linear_solve},
        {"coupling_0d", split.coupling},
        {"active_law", split.active_law},
        {"output", output_time}}}};
  if (beat.has_cavity(1))
    summary["rv"] = ventricle_summary(last_beat, 1, dt, artery);
  results.write_text("hemodynamics.csv", csv.str());
  results.commit(summary, start);
}
} // namespace heart
