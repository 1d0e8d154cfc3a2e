#include "io/csv_table.h"
#include "io/errors.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace heart
{
namespace
{
std::vector<std::string> fields(const std::string& line)
{
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ','))
  {
    const auto b = f.find_first_not_of(" \t\r"), e = f.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : f.substr(b, e - b + 1));
  }
  return out;
}
} // namespace

CsvTable CsvTable::read(const std::filesystem::path& file, const std::vector<std::string>& required,
                        const std::string& what)
{
  std::ifstream in(file);
  if (file.empty() or !in)
    throw InputError(fmt::format("{}: cannot read the CSV file '{}'", what, file.string()));
  std::string line;
  if (!std::getline(in, line))
    throw InputError(fmt::format("{}: '{}' is empty (a header line is needed)", what, file.string()));
  const std::vector<std::string> header = fields(line);
  for (const std::string& name : required)
    if (std::find(header.begin(), header.end(), name) == header.end())
      throw InputError(fmt::format("{}: '{}' has no column '{}' (its header is '{}')", what,
                                   file.string(), name, line));
  CsvTable table;
  for (const std::string& name : header)
    if (!table._columns.try_emplace(name).second)
      throw InputError(fmt::format("{}: '{}' has the column '{}' twice (its header is '{}')", what,
                                   file.string(), name, line));
  for (int number = 2; std::getline(in, line); ++number)
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    const std::vector<std::string> row = fields(line);
    if (row.size() != header.size())
      throw InputError(fmt::format("{}: '{}' line {} has {} fields, the header {}", what,
                                   file.string(), number, row.size(), header.size()));
    for (std::size_t k = 0; k < row.size(); ++k)
    {
      std::size_t used = 0;
      double value = NAN;
      try
      {
        value = std::stod(row[k], &used);
      }
      catch (const std::exception&)
      {
      }
      if (used != row[k].size() or !std::isfinite(value))
        throw InputError(fmt::format("{}: '{}' line {}: '{}' in column '{}' is not a number",
                                     what, file.string(), number, row[k], header[k]));
      table._columns[header[k]].push_back(value);
    }
    ++table._rows;
  }
  if (table._rows == 0)
    throw InputError(fmt::format("{}: '{}' has a header but no rows", what, file.string()));
  return table;
}
} // namespace heart
