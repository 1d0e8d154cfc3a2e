// The configuration: defaults, files, overrides, and every kind of bad input.
#include "io/config.h"
#include "temporary_folder.h"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace heart;
namespace fs = std::filesystem;

namespace
{
/// A file in this process's folder, removed at exit.
fs::path write_file(const std::string& name, const std::string& text)
{
  static const TemporaryFolder folder("heart-config-" + std::to_string(getpid()));
  const fs::path p = folder.path / name;
  std::ofstream(p) << text;
  return p;
}

/// The message of the InputError thrown by f (empty if none).
template <typename F>
std::string input_error(F f)
{
  try
  {
    f();
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(Config, FileThenOverridesInThatOrder)
{
  const auto p = write_file("a.toml", "[geometry]\nkind = \"lv\"\nendo_short_mm = 20\n"
                                      "[fibres]\nendo_deg = 60.5\n");
  const Config c = Config::load(p, {"fibres.endo_deg=55", "geometry.base_z_mm=-1.5e1"});
  EXPECT_EQ(c.string("geometry.kind"), "lv");
  EXPECT_DOUBLE_EQ(c.real("geometry.endo_short_mm"), 20.0); // integer accepted
  EXPECT_DOUBLE_EQ(c.real("fibres.endo_deg"), 55.0);
  EXPECT_DOUBLE_EQ(c.real("geometry.base_z_mm"), -15.0);
}

TEST(Config, DocumentedDumpIsAValidFileWithTheSameValues)
{
  const Config original = Config::load(std::nullopt, {"mesh.size_mm=2.25", "geometry.kind=lv"});
  const std::string text = original.to_toml(true);
  EXPECT_NE(text.find("# unit: mm"), std::string::npos);
  const Config reread = Config::load(write_file("dump.toml", text), {});
  EXPECT_EQ(reread.to_toml(false), original.to_toml(false));
  EXPECT_DOUBLE_EQ(reread.real("mesh.size_mm"), 2.25);
}

TEST(Config, StringsWithQuotesAndBackslashesSurviveTheDump)
{
  // A path as a user may have it (a TOML literal string), written into a
  // patient.toml and read back.
  const std::string path = R"(C:\scans\"patient 1"\times.csv)";
  const Config original = Config::load(
      write_file("literal.toml", fmt::format("[activation]\ntimes_file = '{}'\n", path)), {});
  ASSERT_EQ(original.string("activation.times_file"), path);
  const Config reread = Config::load(write_file("quoted.toml", original.to_toml(false)), {});
  EXPECT_EQ(reread.string("activation.times_file"), path);
}

TEST(Config, UnknownKeysAreErrorsNamingTheKey)
{
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"geometry.endo_shrot_mm=3"}); })
                .find("geometry.endo_shrot_mm"),
            std::string::npos);
  const auto p = write_file("typo.toml", "[fibers]\nendo_deg = 60\n");
  EXPECT_NE(input_error([&] { Config::load(p, {}); }).find("fibers.endo_deg"),
            std::string::npos);
  const auto top = write_file("top.toml", "kind = \"lv\"\n");
  EXPECT_NE(input_error([&] { Config::load(top, {}); }).find("'kind'"), std::string::npos);
}

TEST(Config, TypesRangesAndChoicesAreChecked)
{
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"geometry.endo_short_mm=-3"}); })
                .find("geometry.endo_short_mm"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"geometry.endo_short_mm=0"}); }).find("geometry.endo_short_mm"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"fibres.endo_deg=91"}); }).find("fibres.endo_deg"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"mesh.size_mm=abc"}); }).find("number"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"geometry.kind=rv"}); }).find("biv, lv"),
            std::string::npos);
  const auto p = write_file("type.toml", "[mesh]\nsize_mm = \"big\"\n");
  EXPECT_NE(input_error([&] { Config::load(p, {}); }).find("mesh.size_mm"), std::string::npos);
}

TEST(Config, MalformedOverridesAndFilesAreErrors)
{
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"mesh.size_mm"}); }).find("malformed"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"=3"}); }), "");
  EXPECT_NE(input_error([] { Config::load(fs::path("/nonexistent/heart.toml"), {}); })
                .find("does not exist"),
            std::string::npos);
  const auto bad = write_file("bad.toml", "[mesh]\nsize_mm = = 3\n");
  EXPECT_NE(input_error([&] { Config::load(bad, {}); }).find("line 2"), std::string::npos);
}

TEST(Config, ListsOfNumbersFromFilesAndOverrides)
{
  std::string eighteen = "[";
  for (int i = 1; i <= 18; ++i)
    eighteen += std::to_string(i) + (i < 18 ? ", " : "]");
  const auto p = write_file("list.toml", "[active]\nsegment_tension_kpa = " + eighteen + "\n");
  const Config c = Config::load(p, {});
  ASSERT_EQ(c.numbers("active.segment_tension_kpa").size(), 18u);
  EXPECT_DOUBLE_EQ(c.numbers("active.segment_tension_kpa")[17], 18.0);
  EXPECT_TRUE(Config().numbers("active.segment_tension_kpa").empty());
  const Config d = Config::load(std::nullopt, {"active.segment_tension_kpa=" + eighteen});
  EXPECT_EQ(d.numbers("active.segment_tension_kpa"), c.numbers("active.segment_tension_kpa"));
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"active.segment_tension_kpa=[1, 2]"}); })
                .find("18"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"active.segment_tension_kpa=[1, 2"}); })
                .find("list of numbers"),
            std::string::npos);
  std::string negative = eighteen;
  negative.replace(1, 1, "-1");
  EXPECT_NE(input_error([&] { Config::load(std::nullopt, {"active.segment_tension_kpa=" + negative}); })
                .find("-1"),
            std::string::npos);
}

TEST(Config, ListsOfListsFromFilesOverridesAndTheDump)
{
  const auto p = write_file("groups.toml", "[estimation]\ngroups = [[1, 2, 3], [7], [13, 14]]\n");
  const Config c = Config::load(p, {});
  const std::vector<std::vector<double>> expected = {{1, 2, 3}, {7}, {13, 14}};
  EXPECT_EQ(c.lists("estimation.groups"), expected);
  EXPECT_EQ(Config::load(std::nullopt, {"estimation.groups=[[1, 2, 3], [7], [13, 14]]"})
                .lists("estimation.groups"),
            expected);
  // The dump reads back to the same lists.
  const auto dumped = write_file("groups_dump.toml", c.to_toml(false));
  EXPECT_EQ(Config::load(dumped, {}).lists("estimation.groups"), expected);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"estimation.groups=[1, 2]"}); })
                .find("list of lists"),
            std::string::npos);
  EXPECT_NE(input_error([] { Config::load(std::nullopt, {"estimation.groups=[[1], [19]]"}); })
                .find("19"),
            std::string::npos);
}

TEST(Config, NonFiniteNumbersAreErrorsNamingTheKey)
{
  // Keys without an upper bound, without any bound, and list entries; from
  // --set and from a file (TOML has nan and inf literals).
  for (const std::string set : {"load.lv_pressure_kpa=nan", "material.c1_kpa=inf",
                                "geometry.base_z_mm=-inf", "estimation.initial_kpa=[51, nan]",
                                "estimation.groups=[[1, inf]]"})
  {
    const std::string message = input_error([&] { Config::load(std::nullopt, {set}); });
    const std::string key = set.substr(0, set.find('='));
    EXPECT_NE(message.find(fmt::format("'{}'", key)), std::string::npos) << set;
    EXPECT_NE(message.find("finite"), std::string::npos) << set;
  }
  const auto p = write_file("nan.toml", "[load]\nrv_pressure_kpa = nan\n");
  const std::string message = input_error([&] { Config::load(p, {}); });
  EXPECT_NE(message.find("load.rv_pressure_kpa"), std::string::npos);
  EXPECT_NE(message.find("finite"), std::string::npos);
  // Large finite values are still numbers.
  EXPECT_DOUBLE_EQ(Config::load(std::nullopt, {"material.c1_kpa=1e300"}).real("material.c1_kpa"),
                   1e300);
}
