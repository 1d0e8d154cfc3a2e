#pragma once
// The output directory of a run. Files are written into a hidden staging
// folder inside it and moved into place only by commit(), after the run has
// succeeded: a run that fails leaves no file that looks like a result, and the
// files of an earlier run stay untouched until the new ones replace them. The
// summary lists the files of its run, so that a later run's commit removes
// those of the earlier one that it does not write again. The staging folder
// of a run killed before it could remove it goes with the next run there.
#include <chrono>
#include <filesystem>
#include <mpi.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace heart
{
class ResultDirectory
{
public:
  /// Collective. Creates `path` (and its staging folder) if needed.
  ResultDirectory(MPI_Comm comm, const std::filesystem::path& path);
  ~ResultDirectory();
  ResultDirectory(const ResultDirectory&) = delete;
  ResultDirectory& operator=(const ResultDirectory&) = delete;

  /// Where to write the file `name` (staged until commit). `companions` are
  /// files written alongside it, such as the .h5 of an .xdmf.
  std::filesystem::path file(const std::string& name,
                             const std::vector<std::string>& companions = {});

  /// Writes a text file (rank 0) into the staging folder.
  void write_text(const std::string& name, const std::string& text);

  /// Writes `view`, the ParaView view of the XDMF file `xdmf` written
  /// (and closed) in this directory, and the view of its facet tags as
  /// `facet_view` if given (rank 0; see paraview_view.h).
  void write_paraview_view(const std::string& xdmf, const std::string& view,
                           const std::string& facet_view = "");

  /// Collective. Adds `wall_time_s` (since `start`), the `provenance`
  /// (version, commit, libraries) and the `files` written to the summary,
  /// removes the earlier summary `summary_name` and the files it listed that
  /// this run did not write, and moves every staged file into place, the
  /// summary last: its presence marks a complete result. What it replaces
  /// is moved aside until then: a commit that fails leaves it as it was.
  void commit(nlohmann::json summary, std::chrono::steady_clock::time_point start,
              const std::string& summary_name = "summary.json");

  /// Writes `text` to `name` directly in the directory (not staged), by a
  /// temporary file and a rename, so that it is always whole (rank 0).
  void write_now(const std::string& name, const std::string& text) const;

  /// Removes `name` from the directory, if there (rank 0).
  void remove_now(const std::string& name) const;

private:
  /// Replaces the earlier result, the one `summary_name` describes, with
  /// the staged files (rank 0).
  void move_into_place(const std::string& summary_name);

  MPI_Comm _comm;
  int _rank;
  std::filesystem::path _path, _staging;
  std::vector<std::string> _names;
  bool _committed = false;
  bool _keep_staging = false; ///< a failed commit left earlier results in it
};
} // namespace heart
