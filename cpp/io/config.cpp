#include "io/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <toml++/toml.h>

namespace heart
{
namespace
{
const ConfigKey& declaration(const std::string& name)
{
  for (const ConfigKey& key : config_schema())
    if (key.name == name)
      return key;
  throw InputError(fmt::format(
      "unknown configuration key '{}' (`heart config` lists every key)", name));
}

std::string type_name(const ConfigValue& v)
{
  constexpr const char* names[] = {"a boolean", "an integer", "a number",
                                   "a string", "a list of numbers", "a list of lists of numbers"};
  return names[v.index()];
}

std::string real_text(double x)
{
  std::string s = fmt::format("{}", x);
  // TOML needs a decimal point or exponent to read a float back.
  if (s.find_first_of(".eE") == std::string::npos and s.find_first_of("ni") == std::string::npos)
    s += ".0";
  return s;
}

std::string list_text(const std::vector<double>& x)
{
  std::vector<std::string> items;
  for (double e : x)
    items.push_back(real_text(e));
  return fmt::format("[{}]", fmt::join(items, ", "));
}

/// A TOML basic string: quoted, with what a path may hold (quotes,
/// backslashes, control characters) escaped.
std::string toml_string(const std::string& x)
{
  std::string quoted = "\"";
  for (const char c : x)
    if (c == '"' or c == '\\')
      quoted += {'\\', c};
    else if (static_cast<unsigned char>(c) < 0x20 or c == 0x7f)
      quoted += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
    else
      quoted += c;
  return quoted + "\"";
}

std::string text(const ConfigValue& v)
{
  return std::visit(
      [](const auto& x) -> std::string
      {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, bool>)
          return x ? "true" : "false";
        else if constexpr (std::is_same_v<X, std::string>)
          return toml_string(x);
        else if constexpr (std::is_same_v<X, double>)
          return real_text(x);
        else if constexpr (std::is_same_v<X, std::vector<double>>)
          return list_text(x);
        else if constexpr (std::is_same_v<X, std::vector<std::vector<double>>>)
        {
          std::vector<std::string> items;
          for (const auto& e : x)
            items.push_back(list_text(e));
          return fmt::format("[{}]", fmt::join(items, ", "));
        }
        else
          return fmt::format("{}", x);
      },
      v);
}

/// The admissible interval of a number, as "(0, inf)".
std::string range(const ConfigKey& key)
{
  return fmt::format("{}{}, {}{}", key.min_exclusive or !key.min ? "(" : "[",
                     key.min ? fmt::format("{}", *key.min) : "-inf",
                     key.max ? fmt::format("{}", *key.max) : "inf",
                     key.max ? "]" : ")");
}

/// The numbers of a TOML array of numbers; nullopt for anything else.
std::optional<std::vector<double>> numbers_of(const toml::node& node)
{
  const toml::array* a = node.as_array();
  if (!a or !std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_number(); }))
    return std::nullopt;
  std::vector<double> x;
  for (const toml::node& e : *a)
    x.push_back(*e.value<double>());
  return x;
}

/// Converts a parsed TOML node to the key's type (an integer is accepted
/// where a number is expected).
ConfigValue from_toml(const ConfigKey& key, const toml::node& node)
{
  switch (key.fallback.index())
  {
  case 0:
    if (auto b = node.value_exact<bool>())
      return *b;
    break;
  case 1:
    if (auto i = node.value_exact<std::int64_t>())
      return *i;
    break;
  case 2:
    if (node.is_number())
      return *node.value<double>();
    break;
  case 3:
    if (auto s = node.value_exact<std::string>())
      return *s;
    break;
  case 4:
    if (auto x = numbers_of(node))
      return *x;
    break;
  case 5:
    if (const toml::array* a = node.as_array())
    {
      std::vector<std::vector<double>> lists;
      for (const toml::node& e : *a)
      {
        auto x = numbers_of(e);
        if (!x)
          break;
        lists.push_back(*x);
      }
      if (lists.size() == a->size())
        return lists;
    }
    break;
  }
  throw InputError(fmt::format("configuration key '{}' must be {}", key.name,
                               type_name(key.fallback)));
}

template <typename X>
bool parse_number(const std::string& s, X& x)
{
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, x);
  return ec == std::errc() and ptr == end;
}
/// One key of the TOML dump, with its documentation if asked.
void write_key(std::ostringstream& out, const ConfigKey& key, const ConfigValue& value,
               bool documented)
{
  if (documented)
  {
    std::string range;
    if (!key.choices.empty())
      range = fmt::format("one of {}", fmt::join(key.choices, ", "));
    else if (key.min or key.max)
      range = heart::range(key);
    if (key.length)
      range = fmt::format("{} numbers in {} (or an empty list)", key.length, range);
    out << "# " << key.meaning << "\n# unit: "
        << (key.unit.empty() ? "-" : key.unit)
        << (range.empty() ? "" : "; range: " + range)
        << "; default: " << text(key.fallback) << "\n";
  }
  out << key.name.substr(key.name.find('.') + 1) << " = " << text(value) << "\n";
}

} // namespace

Config::Config()
{
  for (const ConfigKey& key : config_schema())
    _values[key.name] = key.fallback;
}

Config Config::load(const std::optional<std::filesystem::path>& file,
                    const std::vector<std::string>& overrides)
{
  Config config;
  if (file)
  {
    if (!std::filesystem::is_regular_file(*file))
      throw InputError(fmt::format(
          "configuration file '{}' does not exist or is not a file",
          file->string()));
    toml::table root;
    try
    {
      root = toml::parse_file(file->string());
    }
    catch (const toml::parse_error& e)
    {
      throw InputError(fmt::format(
          "configuration file '{}' is not valid TOML (line {}, column {}): {}",
          file->string(), e.source().begin.line, e.source().begin.column,
          e.description()));
    }
    for (const auto& [section, node] : root)
    {
      const toml::table* table = node.as_table();
      if (!table)
        throw InputError(fmt::format(
            "'{}' in '{}' must be a [section]; keys are section.key",
            section.str(), file->string()));
      for (const auto& [name, value] : *table)
      {
        const std::string full = fmt::format("{}.{}", section.str(), name.str());
        try
        {
          config.set(full, from_toml(declaration(full), value));
        }
        catch (const InputError& e)
        {
          throw InputError(fmt::format("{}: {}", file->string(), e.what()));
        }
      }
    }
  }
  for (const std::string& o : overrides)
  {
    const auto eq = o.find('=');
    if (eq == std::string::npos or eq == 0)
      throw InputError(fmt::format(
          "--set '{}' is malformed: expected section.key=value", o));
    config.set_text(o.substr(0, eq), o.substr(eq + 1));
  }
  return config;
}

void Config::set_text(const std::string& name, const std::string& value)
{
  const ConfigKey& key = declaration(name);
  const auto bad = [&]()
  {
    return InputError(fmt::format("configuration key '{}' must be {}, not '{}'",
                                  name, type_name(key.fallback), value));
  };
  switch (key.fallback.index())
  {
  case 0:
    if (value != "true" and value != "false")
      throw bad();
    set(name, value == "true");
    return;
  case 1:
  {
    std::int64_t i;
    if (!parse_number(value, i))
      throw bad();
    set(name, i);
    return;
  }
  case 2:
  {
    double x;
    if (!parse_number(value, x))
      throw bad();
    set(name, x);
    return;
  }
  case 4:
  case 5:
  {
    toml::table t;
    try
    {
      t = toml::parse("value = " + value);
    }
    catch (const toml::parse_error&)
    {
      throw bad();
    }
    set(name, from_toml(key, *t.get("value")));
    return;
  }
  default:
  {
    std::string s = value;
    if (s.size() >= 2 and s.front() == '"' and s.back() == '"')
      s = s.substr(1, s.size() - 2);
    set(name, s);
  }
  }
}

void Config::set(const std::string& name, const ConfigValue& value)
{
  const ConfigKey& key = declaration(name);
  if (value.index() != key.fallback.index())
    throw InputError(fmt::format("configuration key '{}' must be {}", name,
                                 type_name(key.fallback)));
  if (const auto* s = std::get_if<std::string>(&value);
      s and !key.choices.empty()
      and std::find(key.choices.begin(), key.choices.end(), *s)
              == key.choices.end())
  {
    throw InputError(fmt::format("configuration key '{}' is '{}'; it must be "
                                 "one of: {}",
                                 name, *s, fmt::join(key.choices, ", ")));
  }
  std::vector<double> numbers;
  if (value.index() == 1)
    numbers = {double(std::get<std::int64_t>(value))};
  else if (value.index() == 2)
    numbers = {std::get<double>(value)};
  else if (value.index() == 4)
  {
    numbers = std::get<std::vector<double>>(value);
    if (key.length and !numbers.empty() and numbers.size() != key.length)
      throw InputError(fmt::format("configuration key '{}' has {} entries; it must "
                                   "have {} (or none)",
                                   name, numbers.size(), key.length));
  }
  else if (value.index() == 5)
    for (const auto& list : std::get<std::vector<std::vector<double>>>(value))
      numbers.insert(numbers.end(), list.begin(), list.end());
  for (double x : numbers)
  {
    // NaN and inf slip through one-sided or absent bounds and fail much
    // later, inside a solver: reject them here, where the key is known.
    if (!std::isfinite(x))
      throw InputError(value.index() >= 4
                           ? fmt::format("configuration key '{}' has the entry {}; every entry "
                                         "must be a finite number",
                                         name, x)
                           : fmt::format("configuration key '{}' is {}; it must be a finite number",
                                         name, x));
    const bool below
        = key.min and (key.min_exclusive ? !(x > *key.min) : !(x >= *key.min));
    const bool above = key.max and !(x <= *key.max);
    if (below or above)
    {
      throw InputError(fmt::format("configuration key '{}' is {} {}; it must "
                                   "be in {}",
                                   name, x, key.unit, range(key)));
    }
  }
  _values[name] = value;
}

const ConfigValue& Config::get(const std::string& name) const
{
  auto it = _values.find(name);
  if (it == _values.end())
    throw std::logic_error("undeclared configuration key " + name);
  return it->second;
}

bool Config::boolean(const std::string& key) const
{
  return std::get<bool>(get(key));
}
std::int64_t Config::integer(const std::string& key) const
{
  return std::get<std::int64_t>(get(key));
}
double Config::real(const std::string& key) const
{
  return std::get<double>(get(key));
}
const std::string& Config::string(const std::string& key) const
{
  return std::get<std::string>(get(key));
}
const std::vector<double>& Config::numbers(const std::string& key) const
{
  return std::get<std::vector<double>>(get(key));
}

const std::vector<std::vector<double>>& Config::lists(const std::string& key) const
{
  return std::get<std::vector<std::vector<double>>>(get(key));
}

std::string Config::to_toml(bool documented) const
{
  // Sections in the order they first appear, each written once (as TOML
  // wants), with all of its keys.
  std::vector<std::string> sections;
  for (const ConfigKey& key : config_schema())
  {
    const std::string s = key.name.substr(0, key.name.find('.'));
    if (std::find(sections.begin(), sections.end(), s) == sections.end())
      sections.push_back(s);
  }
  std::ostringstream out;
  for (const std::string& section : sections)
  {
    out << (section == sections.front() ? "" : "\n") << "[" << section << "]\n";
    for (const ConfigKey& key : config_schema())
      if (key.name.substr(0, key.name.find('.')) == section)
        write_key(out, key, get(key.name), documented);
  }
  return out.str();
}

} // namespace heart
