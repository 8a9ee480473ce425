// Run-time plug-ins (experiments/plugin.h): a plug-in's components and keys join the registries
// and work in run, keys and batch; a bad plug-in is one line of error, a non-zero exit and nothing
// written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "batch_test_support.h"
#include "controller/controller_registry.h"
#include "experiments/plugin.h"
#include "experiments/run.h"
#include "fieldtrack/version.h"

namespace {

namespace fs = std::filesystem;

using ft::testing::fieldtrack;

fs::path tempDir(const std::string& name) {
  const fs::path d = ft::testing::freshDir(name);
  fs::remove_all(d);  // a directory the command must not create
  return d;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// A bad plug-in stops the command before anything is written, with one line naming the file.
void expectRefused(const std::string& plugin, const std::string& why, const std::string& name) {
  const fs::path out = tempDir("ft_plugin_" + name);
  const auto r =
      fieldtrack("run --plugin " + plugin + " --set plant=kinematic --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(plugin), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Plugin, AMissingFileIsOneLineAndNothingIsWritten) {
  expectRefused("/nonexistent/libmine.so", "no such file", "missing");
}

TEST(Plugin, AFileThatIsNoLibraryIsOneLineAndNothingIsWritten) {
  const fs::path bad = fs::path(::testing::TempDir()) / "ft_plugin_garbage.so";
  std::ofstream(bad) << "this is not an ELF file\n";
  expectRefused(bad.string(), "cannot be loaded", "garbage");
}

TEST(Plugin, ALibraryWithoutTheEntryPointsIsNamedNoPlugin) {
  expectRefused(NOT_A_PLUGIN, "not a fieldtrack plug-in", "notplugin");
}

TEST(Plugin, APluginBuiltAgainstAnotherVersionIsRefusedNamingBothVersions) {
  const fs::path out = tempDir("ft_plugin_old");
  const auto r = fieldtrack(std::string("keys --plugin ") + OLD_PLUGIN);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("built against fieldtrack 0.0.1-test"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::string("this is fieldtrack ") + ft::kVersion), std::string::npos)
      << r.output;
  expectRefused(OLD_PLUGIN, "0.0.1-test", "old");
}

TEST(Plugin, APluginWhoseKeyClashesWithABuiltInIsRefusedWhole) {
  expectRefused(BAD_KEY_PLUGIN, "'nmpc.horizon' is declared by", "badkey");
  // In one process: the refusal leaves no component behind, and the key table works.
  EXPECT_THROW(ft::loadPlugin(BAD_KEY_PLUGIN), ft::PluginError);
  EXPECT_EQ(ft::controllerRegistry().find("test_bad"), nullptr);
  EXPECT_EQ(ft::Scenario::defaults().getInt("nmpc.horizon"), 15);
  EXPECT_TRUE(ft::loadedPlugins().empty());
}

TEST(Plugin, KeysListsThePluginsKeysOnlyWhenItIsLoaded) {
  const auto with = fieldtrack(std::string("keys --plugin ") + HOLD_PLUGIN);
  ASSERT_EQ(with.exit_code, 0) << with.output;
  EXPECT_NE(with.output.find("test_hold.speed_mps"), std::string::npos);
  EXPECT_NE(with.output.find("nmpc|pure_pursuit|stanley|lqr|test_hold"), std::string::npos);
  const auto without = fieldtrack("keys");
  ASSERT_EQ(without.exit_code, 0);
  EXPECT_EQ(without.output.find("test_hold"), std::string::npos);
}

TEST(Plugin, ARunWithThePluginsControllerRecordsThePlugin) {
  const fs::path out = tempDir("ft_plugin_run");
  const auto r = fieldtrack(std::string("run --plugin ") + HOLD_PLUGIN +
                            " --set plant=kinematic --set controller=test_hold"
                            " --set test_hold.speed_mps=1.25 --set duration_s=10 --out " +
                            out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j;
  std::ifstream(out / "summary.json") >> j;
  EXPECT_EQ(j["controller"], "test_hold");
  EXPECT_EQ(j["scenario"]["test_hold"]["speed_mps"], 1.25);
  ASSERT_EQ(j["plugins"].size(), 1u);
  EXPECT_EQ(j["plugins"][0]["path"], fs::canonical(HOLD_PLUGIN).string());
  EXPECT_EQ(j["plugins"][0]["components"][0], "controller test_hold");
  // The command reached the plant: the wheel speed is the plug-in's.
  std::ifstream samples(out / "samples.csv");
  std::string header, row;
  std::getline(samples, header);
  std::getline(samples, row);
  EXPECT_NE(row.find(",1.25,"), std::string::npos) << row;
}

TEST(Plugin, WithoutThePluginItsControllerIsAnErrorThatSaysSo) {
  const fs::path out = tempDir("ft_plugin_absent");
  const auto r = fieldtrack("run --set controller=test_hold --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'controller'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("needs --plugin FILE"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Plugin, ABatchRunsThePluginsControllerBesideTheNmpc) {
  const fs::path out = tempDir("ft_plugin_batch");
  const auto r = fieldtrack(std::string("batch --plugin ") + HOLD_PLUGIN +
                            " --set plant=kinematic --set duration_s=10 --runs 1 --jobs 2"
                            " --vary controller=nmpc,test_hold --out " +
                            out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s;
  std::ifstream(out / "batch_summary.json") >> s;
  ASSERT_EQ(s["alternatives"].size(), 2u);
  for (const auto& a : s["alternatives"]) EXPECT_EQ(a["ok"], 1) << a["label"];
}

TEST(Plugin, LoadingRegistersTheComponentAndAScenarioMadeBeforeIsRefused) {
  const ft::Scenario before = ft::Scenario::defaults();
  const ft::LoadedPlugin& p = ft::loadPlugin(HOLD_PLUGIN);
  EXPECT_EQ(&ft::loadPlugin(HOLD_PLUGIN), &p);  // a second load is a no-op
  EXPECT_THROW(ft::loadPlugin(OLD_PLUGIN), ft::PluginError);
  EXPECT_EQ(ft::loadedPlugins().size(), 1u);
  ASSERT_NE(ft::controllerRegistry().find("test_hold"), nullptr);
  EXPECT_EQ(ft::controllerRegistry().find("test_hold")->origin, p.path);
  EXPECT_THROW(before.getInt("seed"), std::logic_error);
  ft::Scenario sc = ft::Scenario::defaults();
  sc.set("controller=test_hold");
  sc.set("plant=kinematic");
  sc.set("duration_s=5");
  const ft::RunResult r = ft::runScenario(sc);
  EXPECT_EQ(r.controller_name, "test_hold");
  EXPECT_GT(r.recorder.samples().back().truth.x(ft::Ix::y), 1.0);  // it drove off
}

}  // namespace
