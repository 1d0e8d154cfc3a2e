#pragma once
// The run configuration: one typed value for every key of the schema.
//
// Every key the program understands is declared once, in config_schema.cpp,
// with its type, unit, default, admissible range and meaning. A TOML file and
// `--set section.key=value` overrides can only change declared keys; anything
// else is an error that names the key, so a typo is never silently ignored.

#include "io/errors.h"
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace heart
{

using ConfigValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                 std::vector<std::vector<double>>>;

/// Declaration of one configuration key.
struct ConfigKey
{
  std::string name;    ///< "section.key"
  ConfigValue fallback; ///< default value; fixes the type
  std::string unit;    ///< "mm", "deg", "" for dimensionless
  std::string meaning;
  std::optional<double> min = {}; ///< bounds for numbers (and list entries)
  std::optional<double> max = {};
  bool min_exclusive = false;
  std::vector<std::string> choices = {}; ///< admissible strings, if restricted
  std::size_t length = 0; ///< if not 0, a list is empty or has exactly this length
};

/// All keys of the program, in the order they are documented.
const std::vector<ConfigKey>& config_schema();

class Config
{
public:
  /// The defaults of every key.
  Config();

  /// Defaults, then the file (if given), then each "section.key=value".
  static Config load(const std::optional<std::filesystem::path>& file,
                     const std::vector<std::string>& overrides);

  bool boolean(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  double real(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;
  const std::vector<std::vector<double>>& lists(const std::string& key) const;

  /// Set a key from its text form (as after `=` in `--set`), checked.
  void set_text(const std::string& key, const std::string& text);

  /// The configuration as TOML; with `documented`, each key is preceded by
  /// its unit, range and meaning (the reference printed by `heart config`).
  std::string to_toml(bool documented) const;

private:
  void set(const std::string& key, const ConfigValue& value);
  const ConfigValue& get(const std::string& key) const;
  std::map<std::string, ConfigValue> _values;
};

} // namespace heart
