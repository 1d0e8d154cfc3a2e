// A folder for a test's files.
#pragma once

#include <filesystem>
#include <string>

/// A folder `name` in the system's temporary folder: emptied when made,
/// removed with all in it when destroyed.
struct TemporaryFolder
{
  explicit TemporaryFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / name)
  {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TemporaryFolder() { std::filesystem::remove_all(path); }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;

  const std::filesystem::path path;
};
