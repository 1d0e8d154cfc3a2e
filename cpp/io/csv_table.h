#pragma once
// A table of numbers read from a CSV file: a header line of column names,
// then one number per column on every line. Every rank reads the file.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace heart
{
class CsvTable
{
public:
  /// Reads `file`; an InputError naming the file and the line if it is
  /// missing, lacks one of the `required` columns, or holds anything but
  /// numbers. `what` says what the file is for (e.g. "activation.times_file").
  static CsvTable read(const std::filesystem::path& file, const std::vector<std::string>& required,
                       const std::string& what);

  const std::vector<double>& column(const std::string& name) const { return _columns.at(name); }
  bool has(const std::string& name) const { return _columns.count(name) > 0; }
  std::size_t rows() const { return _rows; }

private:
  std::map<std::string, std::vector<double>> _columns;
  std::size_t _rows = 0;
};
} // namespace heart
