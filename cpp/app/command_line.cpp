#include "app/command_line.h"
#include "app/commands.h"
#include "io/config.h"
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

  std::optional<std::filesystem::path> mesh_file() const { return optional_path(mesh); }

  Config config() const
  {
    return Config::load(config_file.empty()
                            ? std::nullopt
                            : std::optional<std::filesystem::path>(config_file),
                        overrides);
  }
};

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

  RunOptions mesh_options, config_options;
  std::string check_file;
  CLI::App* config = app.add_subcommand(
      "config", "print every configuration key with its unit, default and "
                "meaning (as a valid TOML file), or check a file");
  config_options.add_to(*config, false);
  config->add_option("--check", check_file, "validate this configuration file and exit")
      ->excludes(config->get_option("--config"));
  CLI::App* mesh = app.add_subcommand(
      "mesh", "generic bi-ventricular (or LV) mesh with AHA segments and fibres");
  mesh_options.add_to(*mesh, true);
  RunOptions inflate_options;
  CLI::App* inflate = app.add_subcommand(
      "inflate", "quasi-static inflation by cavity pressures (and active tension)");
  inflate_options.add_to(*inflate, true, true);
  RunOptions simulate_options;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "heart beats: BCS electromechanics with valves and Windkessel circulation");
  simulate_options.add_to(*simulate, true, true);
  RunOptions observe_options;
  CLI::App* observe = app.add_subcommand(
      "observe", "a truth beat observed at mesh nodes (and cavity volumes), with seeded noise");
  observe_options.add_to(*observe, true, true);
  RunOptions estimate_options;
  std::string observations_file, volumes_file;
  bool resume = false;
  CLI::App* estimate = app.add_subcommand(
      "estimate", "sigma_0 per group of segments from observations by bounded Gauss-Newton");
  estimate_options.add_to(*estimate, true, true);
  estimate->add_option("--observations", observations_file,
                       "CSV t_ms,x_mm,y_mm,z_mm,ux_mm,uy_mm,uz_mm of observed displacements");
  estimate->add_option("--volumes", volumes_file, "CSV t_ms,v_lv_ml[,v_rv_ml] of observed volumes");
  estimate->add_flag("--resume", resume, "continue from OUT/checkpoint.json");

  RunOptions fit_options;
  std::string dicom_folder, reference_folder;
  CLI::App* fit = app.add_subcommand(
      "fit", "the generic heart fitted to a patient's cine MRI (a DICOM folder or NIfTI files) and "
             "tracked over its cycle");
  fit_options.add_to(*fit, true);
  std::vector<std::string> nifti_files;
  CLI::Option* dicom_option
      = fit->add_option("--dicom", dicom_folder, "folder of the cine examination's DICOM files");
  fit->add_option("--nifti", nifti_files,
                  "NIfTI files of the examination instead (4D: columns, rows, slices, phases)")
      ->excludes(dicom_option);
  fit->add_option("--reference", reference_folder,
                  "folder of an analyst's contour points (GPFile_NNN.txt) to measure the fit");

  RunOptions image_options;
  std::string motion_file;
  CLI::App* image = app.add_subcommand(
      "image", "a simulated beat imaged as cine and tagged MRI (DICOM and NIfTI), with its truth");
  image_options.add_to(*image, true);
  image->add_option("--motion", motion_file, "motion.xdmf written by `heart simulate`")
      ->required();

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
    if (*config)
    {
      if (!check_file.empty())
      {
        Config::load(std::filesystem::path(check_file), config_options.overrides);
        if (rank == 0)
          std::cout << check_file << ": valid\n";
      }
      else if (rank == 0)
        std::cout << config_options.config().to_toml(true);
    }
    else if (*mesh)
      run_mesh(mesh_options.config(), mesh_options.out, comm);
    else if (*inflate)
      run_inflate(inflate_options.config(), inflate_options.mesh_file(), inflate_options.out, comm);
    else if (*simulate)
      run_simulate(simulate_options.config(), simulate_options.mesh_file(), simulate_options.out,
                   comm);
    else if (*observe)
      run_observe(observe_options.config(), observe_options.mesh_file(), observe_options.out, comm);
    else if (*estimate)
      run_estimate(estimate_options.config(), estimate_options.mesh_file(),
                   optional_path(observations_file), optional_path(volumes_file),
                   estimate_options.out, resume, comm);
    else if (*fit)
    {
      if (dicom_folder.empty() && nifti_files.empty())
        throw InputError("heart fit needs the examination: --dicom DIR or --nifti FILE...");
      run_fit(fit_options.config(), optional_path(dicom_folder),
              {nifti_files.begin(), nifti_files.end()}, optional_path(reference_folder),
              fit_options.out, comm);
    }
    else if (*image)
      run_image(image_options.config(), motion_file, image_options.out, comm);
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
