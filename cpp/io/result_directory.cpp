#include "io/result_directory.h"
#include "io/config.h"
#include "io/on_rank_zero.h"
#include "io/paraview_view.h"
#include "io/provenance.h"

#include <algorithm>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace heart
{
namespace fs = std::filesystem;

namespace
{
/// This machine's name, as staging folders carry it.
std::string host_name()
{
  char name[256] = {};
  gethostname(name, sizeof(name) - 1);
  return name;
}

/// Removes the staging folders in `path` of runs on this machine whose
/// process is gone (killed, or ended by MPI_Abort, before they could).
void remove_abandoned_staging(const fs::path& path)
{
  const std::string prefix = fmt::format(".incomplete-{}-", host_name());
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(path, ec))
  {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0)
      continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (*end == '\0' and pid > 0 and kill(pid_t(pid), 0) == -1 and errno == ESRCH)
      fs::remove_all(entry.path(), ec);
  }
}

/// Renames that can be undone, in reverse order.
class Renames
{
public:
  void rename(const fs::path& from, const fs::path& to)
  {
    fs::rename(from, to);
    _done.emplace_back(from, to);
  }
  /// False if one could not be undone.
  bool undo() noexcept
  {
    bool undone = true;
    for (auto it = _done.rbegin(); it != _done.rend(); ++it)
    {
      std::error_code ec;
      fs::rename(it->second, it->first, ec);
      undone = undone and !ec;
    }
    _done.clear();
    return undone;
  }

private:
  std::vector<std::pair<fs::path, fs::path>> _done;
};
} // namespace

ResultDirectory::ResultDirectory(MPI_Comm comm, const fs::path& path)
    : _comm(comm), _path(path)
{
  MPI_Comm_rank(comm, &_rank);
  // One staging name for all ranks, unique to this run (a folder of results
  // may be shared between machines).
  const std::string staging
      = _rank == 0 ? fmt::format(".incomplete-{}-{}", host_name(), getpid()) : "";
  _staging = _path / from_rank_zero(comm, staging);
  on_rank_zero(comm,
               [&]
               {
                 if (fs::is_directory(_path))
                   remove_abandoned_staging(_path);
                 std::error_code ec;
                 fs::create_directories(_staging, ec);
                 if (ec)
                   throw InputError(fmt::format("cannot create output directory '{}': {}",
                                                _path.string(), ec.message()));
               });
}

ResultDirectory::~ResultDirectory()
{
  if (_rank == 0 and !_committed and !_keep_staging)
  {
    std::error_code ec;
    fs::remove_all(_staging, ec);
  }
}

fs::path ResultDirectory::file(const std::string& name,
                               const std::vector<std::string>& companions)
{
  _names.insert(_names.end(), companions.begin(), companions.end());
  _names.push_back(name);
  return _staging / name;
}

void ResultDirectory::write_text(const std::string& name, const std::string& text)
{
  const fs::path path = file(name);
  if (_rank == 0)
  {
    std::ofstream out(path);
    out << text;
    if (!out)
      throw std::runtime_error("cannot write " + path.string());
  }
}

void ResultDirectory::write_paraview_view(const std::string& xdmf, const std::string& view,
                                          const std::string& facet_view)
{
  const fs::path view_path = file(view);
  const std::optional<fs::path> facet_path
      = facet_view.empty() ? std::nullopt : std::optional<fs::path>(file(facet_view));
  if (_rank == 0)
    heart::write_paraview_view(_staging / xdmf, view_path, facet_path);
}

void ResultDirectory::write_now(const std::string& name, const std::string& text) const
{
  if (_rank != 0)
    return;
  const fs::path temporary = _staging / (name + ".part");
  {
    std::ofstream out(temporary);
    out << text;
    if (!out)
      throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, _path / name);
}

void ResultDirectory::remove_now(const std::string& name) const
{
  if (_rank == 0)
    fs::remove(_path / name);
}

void ResultDirectory::move_into_place(const std::string& summary_name)
{
  const fs::path earlier = _path / summary_name;
  std::vector<std::string> earlier_files;
  if (fs::is_regular_file(earlier))
  {
    try
    {
      earlier_files = nlohmann::json::parse(std::ifstream(earlier))
                          .value("files", std::vector<std::string>{});
    }
    catch (const nlohmann::json::exception&)
    {
      // An earlier summary that lists nothing leaves its files in place.
    }
  }
  // What goes: the earlier summary first (no moment shows a summary beside
  // files of another run), then its files and whatever this run replaces.
  std::vector<std::string> replaced = {summary_name};
  for (const std::string& name : earlier_files) // names in this folder only, as summaries list
    if (!name.empty() and name != "." and name != ".."
        and fs::path(name) == fs::path(name).filename())
      replaced.push_back(name);
  replaced.insert(replaced.end(), _names.begin(), _names.end());
  // The summary marks a complete result: it goes in last.
  std::stable_partition(_names.begin(), _names.end(),
                        [&](const std::string& n) { return n != summary_name; });
  // Moved aside, not removed, until the new result is in place: a commit
  // that fails puts the earlier result back as it was.
  const fs::path aside = _staging / ".replaced";
  Renames renames;
  try
  {
    fs::create_directory(aside);
    for (const std::string& name : replaced)
      if (fs::exists(fs::symlink_status(_path / name)) and !fs::exists(aside / name))
        renames.rename(_path / name, aside / name);
    for (const std::string& name : _names)
      if (fs::exists(_staging / name) and !fs::exists(_path / name))
        renames.rename(_staging / name, _path / name);
  }
  catch (const fs::filesystem_error& e)
  {
    const bool undone = renames.undo();
    _keep_staging = !undone;
    throw std::runtime_error(fmt::format(
        "cannot move the results into '{}' ({}); {}", _path.string(), e.what(),
        undone ? std::string("the earlier results there are as they were")
               : fmt::format("the earlier results are in '{}': move them back before the "
                             "next run there",
                             aside.string())));
  }
  std::error_code ec; // the result is in place: a staging folder left goes with the next run
  fs::remove_all(_staging, ec);
}

void ResultDirectory::commit(nlohmann::json summary, std::chrono::steady_clock::time_point start,
                             const std::string& summary_name)
{
  summary["wall_time_s"]
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["provenance"] = provenance_json();
  std::vector<std::string> files = _names;
  std::ranges::sort(files);
  files.erase(std::unique(files.begin(), files.end()), files.end());
  summary["files"] = files;
  write_text(summary_name, summary.dump(2) + "\n");
  MPI_Barrier(_comm);
  on_rank_zero(_comm, [&] { move_into_place(summary_name); });
  _committed = true;
  MPI_Barrier(_comm);
  spdlog::info("wrote {} in {:.1f} s", _path.string(), summary["wall_time_s"].get<double>());
}
} // namespace heart
