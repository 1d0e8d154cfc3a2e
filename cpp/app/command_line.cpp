#include "app/command_line.h"
#include "app/commands.h"
#include "io/config.h"
#include "io/errors.h"
#include "io/on_rank_zero.h"
#include "io/provenance.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <spdlog/spdlog.h>

namespace heart
{
namespace
{
std::optional<std::filesystem::path> optional_path(const std::string& s)
{
  return s.empty() ? std::nullopt : std::optional<std::filesystem::path>(s);
}

/// Options every computing subcommand shares.
struct RunOptions
{
  std::string config_file;
  std::vector<std::string> overrides;
  std::string out, mesh;

  void add_to(CLI::App& command, bool with_out, bool with_mesh = false)
  {
    command.add_option("--config", config_file, "configuration file (TOML)");
    command.add_option("--set", overrides,
                       "override one key: section.key=value (repeatable)");
    if (with_out)
      command.add_option("--out", out, "output directory")->required();
    if (with_mesh)
      command.add_option("--mesh", mesh,
                         "mesh.xdmf written by `heart mesh` (default: build the configured heart)");
  }

  /// A subcommand of `app` that writes into --out, with these options.
  CLI::App* add_subcommand(CLI::App& app, const std::string& name, const std::string& description,
                           bool with_mesh)
  {
    CLI::App* command = app.add_subcommand(name, description);
    add_to(*command, true, with_mesh);
    return command;
  }

  std::optional<std::filesystem::path> mesh_file() const { return optional_path(mesh); }

  Config config() const
  {
    return Config::load(config_file.empty()
                            ? std::nullopt
                            : std::optional<std::filesystem::path>(config_file),
                        overrides);
  }
};

/// The subcommands, their options, and the run of the one given.
class Subcommands
{
public:
  /// Declares them in `app`.
  explicit Subcommands(CLI::App& app);
  /// Runs the subcommand the parsed command line names.
  void run(MPI_Comm comm) const;

private:
  RunOptions _config_options, _mesh_options, _inflate_options, _simulate_options,
      _observe_options, _estimate_options, _fit_options, _image_options;
  std::string _check_file, _observations_file, _volumes_file, _dicom_folder, _reference_folder,
      _motion_file;
  std::vector<std::string> _nifti_files;
  bool _resume = false;
  CLI::App *_config, *_mesh, *_inflate, *_simulate, *_observe, *_estimate, *_fit, *_image;
};

Subcommands::Subcommands(CLI::App& app)
{
  _config = app.add_subcommand("config", "print every configuration key with its unit, default "
                                         "and meaning (as a valid TOML file), or check a file");
  _config_options.add_to(*_config, false);
  _config->add_option("--check", _check_file, "validate this configuration file and exit")
      ->excludes(_config->get_option("--config"));
  _mesh = _mesh_options.add_subcommand(
      app, "mesh", "generic bi-ventricular (or LV) mesh with AHA segments and fibres", false);
  _inflate = _inflate_options.add_subcommand(
      app, "inflate", "quasi-static inflation by cavity pressures (and active tension)", true);
  _simulate = _simulate_options.add_subcommand(
      app, "simulate", "heart beats: BCS electromechanics with valves and Windkessel circulation",
      true);
  _observe = _observe_options.add_subcommand(
      app, "observe",
      "a truth beat observed at mesh nodes (and cavity volumes), with seeded noise", true);
  _estimate = _estimate_options.add_subcommand(
      app, "estimate",
      "sigma_0 per group of segments from observations by bounded Gauss-Newton", true);
  _estimate->add_option("--observations", _observations_file,
                        "CSV t_ms,x_mm,y_mm,z_mm,ux_mm,uy_mm,uz_mm of observed displacements");
  _estimate->add_option("--volumes", _volumes_file,
                        "CSV t_ms,v_lv_ml[,v_rv_ml] of observed volumes");
  _estimate->add_flag("--resume", _resume, "continue from OUT/checkpoint.json");
  _fit = _fit_options.add_subcommand(app, "fit",
                                     "the generic heart fitted to a patient's cine MRI (a DICOM "
                                     "folder or NIfTI files) and tracked over its cycle",
                                     false);
  CLI::Option* dicom_option
      = _fit->add_option("--dicom", _dicom_folder, "folder of the cine examination's DICOM files");
  _fit->add_option("--nifti", _nifti_files,
                   "NIfTI files of the examination instead (4D: columns, rows, slices, phases)")
      ->excludes(dicom_option);
  _fit->add_option("--reference", _reference_folder,
                   "folder of an analyst's contour points (GPFile_NNN.txt) to measure the fit");
  _image = _image_options.add_subcommand(
      app, "image",
      "a simulated beat imaged as cine and tagged MRI (DICOM and NIfTI), with its truth", false);
  _image->add_option("--motion", _motion_file, "motion.xdmf written by `heart simulate`")
      ->required();
}

void Subcommands::run(MPI_Comm comm) const
{
  if (*_config)
  {
    if (!_check_file.empty())
    {
      Config::load(std::filesystem::path(_check_file), _config_options.overrides);
      on_rank_zero(comm, [&] { std::cout << _check_file << ": valid\n"; });
    }
    else
    {
      const std::string toml = _config_options.config().to_toml(true);
      on_rank_zero(comm, [&] { std::cout << toml; });
    }
  }
  else if (*_mesh)
    run_mesh(_mesh_options.config(), _mesh_options.out, comm);
  else if (*_inflate)
    run_inflate(_inflate_options.config(), _inflate_options.mesh_file(), _inflate_options.out,
                comm);
  else if (*_simulate)
    run_simulate(_simulate_options.config(), _simulate_options.mesh_file(), _simulate_options.out,
                 comm);
  else if (*_observe)
    run_observe(_observe_options.config(), _observe_options.mesh_file(), _observe_options.out,
                comm);
  else if (*_estimate)
    run_estimate(_estimate_options.config(), _estimate_options.mesh_file(),
                 optional_path(_observations_file), optional_path(_volumes_file),
                 _estimate_options.out, _resume, comm);
  else if (*_fit)
  {
    if (_dicom_folder.empty() && _nifti_files.empty())
      throw InputError("heart fit needs the examination: --dicom DIR or --nifti FILE...");
    run_fit(_fit_options.config(), optional_path(_dicom_folder),
            {_nifti_files.begin(), _nifti_files.end()}, optional_path(_reference_folder),
            _fit_options.out, comm);
  }
  else if (*_image)
    run_image(_image_options.config(), _motion_file, _image_options.out, comm);
}

std::vector<std::string> subcommand_names(const CLI::App& app)
{
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(command->get_name());
  return names;
}
} // namespace

int run_command_line(int argc, char* argv[], MPI_Comm comm)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  spdlog::set_pattern("[%H:%M:%S] %v");
  if (rank != 0)
    spdlog::set_level(spdlog::level::off);

  CLI::App app{"heart: a generic heart model, its electromechanics and the estimation of "
               "contractility per segment, after Sermesant et al. 2006"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return version_text(); },
                       "print the version, the git commit and the versions of DOLFINx, PETSc "
                       "and gmsh, and exit");
  const Subcommands subcommands(app);

  // CLI11 would take an unknown first word for a stray argument and only say
  // that a subcommand is required.
  if (const std::vector<std::string> names = subcommand_names(app);
      argc > 1 and argv[1][0] != '-'
      and std::find(names.begin(), names.end(), argv[1]) == names.end())
  {
    if (rank == 0)
      std::cerr << fmt::format("heart: error: unknown subcommand '{}'; the subcommands are: {}\n",
                               argv[1], fmt::join(names, ", "));
    return 2;
  }
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    // --help and --version exit 0; every mistake on the command line is bad input.
    const int code = rank == 0 ? app.exit(e) : e.get_exit_code();
    return code == 0 ? 0 : 2;
  }

  try
  {
    subcommands.run(comm);
    return 0;
  }
  catch (const InputError& e)
  {
    if (rank == 0)
      std::cerr << "heart: error: " << e.what() << "\n";
    return 2;
  }
  catch (const ComputationError& e)
  {
    if (rank == 0)
      std::cerr << "heart: error: " << e.what() << "\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    // May have been thrown on one rank only: end them all.
    std::cerr << "heart: error (rank " << rank << "): " << e.what() << "\n";
    MPI_Abort(comm, 1);
    return 1;
  }
}
} // namespace heart
