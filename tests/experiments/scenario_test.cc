#include "experiments/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

namespace ft {
namespace {

namespace fs = std::filesystem;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Text with 17 significant digits: more than enough, so it names exactly `v`.
std::string digits17(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

/// what() of the ScenarioError `f` throws, or a note that it threw none.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no ScenarioError)";
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Tests that read and write scenario files, each in a folder of its own.
class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::path(::testing::TempDir()) /
           ("scenario_test_" + std::to_string(::getpid()) + "_" + test);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Writes `content` to `name` in this test's folder; returns its path.
  std::string write(const std::string& name, const std::string& content) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }

  /// The error of merging `content` into the defaults, from a file called scenario.yaml.
  std::string yamlError(const std::string& content) const {
    const std::string path = write("scenario.yaml", content);
    return errorOf([&] { Scenario::defaults().mergeYamlFile(path); });
  }

  std::string scenarioPath() const { return (dir_ / "scenario.yaml").string(); }

  fs::path dir_;
};

// ---- Round trips -------------------------------------------------------------------------------

TEST_F(ScenarioFiles, DefaultsRoundTripThroughYamlIdentically) {
  const std::string yaml = Scenario::defaults().toYaml("test");
  const std::string path = write("resolved.yaml", yaml);
  Scenario loaded = Scenario::fromPreset("mud");  // starts elsewhere: the file must set it all
  loaded.mergeYamlFile(path);
  EXPECT_EQ(loaded.toYaml("test"), yaml);
}

TEST_F(ScenarioFiles, DoublesRoundTripBitExact) {
  const double third = 1.0 / 3.0, tenth = 0.1, tiny = 4.9406564584124654e-324, minus_zero = -0.0;
  Scenario s = Scenario::defaults();
  s.set("nmpc.weight_x", digits17(tenth), "test");
  s.set("nmpc.weight_y", digits17(third), "test");
  s.set("nmpc.levenberg_marquardt", digits17(tiny), "test");
  s.set("nmpc.speed_min_mps", "-0", "test");
  EXPECT_EQ(s.text("nmpc.weight_x"), "0.1");  // the shortest text that reads back exactly

  const std::string path = write("resolved.yaml", s.toYaml("test"));
  Scenario loaded = Scenario::defaults();
  loaded.mergeYamlFile(path);
  EXPECT_EQ(bits(loaded.getDouble("nmpc.weight_x")), bits(tenth));
  EXPECT_EQ(bits(loaded.getDouble("nmpc.weight_y")), bits(third));
  EXPECT_EQ(bits(loaded.getDouble("nmpc.levenberg_marquardt")), bits(tiny));
  EXPECT_EQ(bits(loaded.getDouble("nmpc.speed_min_mps")), bits(minus_zero));
  EXPECT_EQ(loaded.toYaml("test"), s.toYaml("test"));
}

TEST_F(ScenarioFiles, ReferenceFileWithAwkwardNameRoundTrips) {
  const std::string csv = write("ref \"q\" \\ #x: y.csv", "x,y\n0,0\n1,0\n");
  Scenario s = Scenario::defaults();
  s.set("reference.file", csv, "test");
  const std::string path = write("resolved.yaml", s.toYaml("test"));
  Scenario loaded = Scenario::defaults();
  loaded.mergeYamlFile(path);
  EXPECT_EQ(loaded.getString("reference.file"), csv);
}

TEST_F(ScenarioFiles, RelativeReferenceFileResolvesAgainstTheScenarioFolder) {
  write("field.csv", "x,y\n0,0\n1,0\n");
  const std::string path = write("scenario.yaml", "reference:\n  file: field.csv\n");
  Scenario s = Scenario::defaults();
  s.mergeYamlFile(path);
  EXPECT_EQ(s.getString("reference.file"), (fs::absolute(dir_) / "field.csv").string());
}

TEST(Scenario, ToYamlHeaderNamesTheVersionOnEveryLine) {
  const std::string yaml = Scenario::defaults().toYaml("0.1.0 (abc123)\nterrain generator 2");
  EXPECT_NE(yaml.find("\n# fieldtrack 0.1.0 (abc123)\n# terrain generator 2\n"), std::string::npos)
      << yaml;
  EXPECT_EQ(yaml.rfind("# ", 0), 0u);
  EXPECT_EQ(yaml, Scenario::defaults().toYaml("0.1.0 (abc123)\nterrain generator 2"));
}

TEST(Scenario, ToYamlNestsEveryKeyWithItsDoc) {
  const std::string yaml = Scenario::defaults().toYaml("test");
  EXPECT_NE(yaml.find("\nnmpc:\n  steer_rate_max_degps: 35"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\n  horizon: 15"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\nsensors:\n  noise: true"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\n  gps:\n    sigma_m: 0.03"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\n  file: \"\""), std::string::npos) << yaml;
  for (const KeySpec& k : scenarioKeys()) {
    EXPECT_NE(yaml.find("# " + k.doc), std::string::npos) << k.name;
  }
}

TEST(Scenario, ToJsonNestsTheSameValues) {
  const nlohmann::json j = Scenario::defaults().toJson();
  EXPECT_EQ(j.at("plant"), "bullet");
  EXPECT_TRUE(j.at("nmpc").at("horizon").is_number_integer());
  EXPECT_EQ(j.at("nmpc").at("horizon"), 15);
  EXPECT_EQ(j.at("nmpc").at("fixed_params"), false);
  EXPECT_EQ(j.at("sensors").at("gps").at("sigma_m").get<double>(), 0.03);
  EXPECT_EQ(j.at("reference").at("file"), "");
  std::size_t leaves = 0;
  const std::function<void(const nlohmann::json&)> count = [&](const nlohmann::json& node) {
    for (const auto& item : node) item.is_object() ? count(item) : void(++leaves);
  };
  count(j);
  EXPECT_EQ(leaves, scenarioKeys().size());
}

// ---- Composition -------------------------------------------------------------------------------

TEST_F(ScenarioFiles, NestedYamlMapsBecomeDottedKeys) {
  const std::string path = write("scenario.yaml",
                                 "nmpc:\n"
                                 "  horizon: 20\n"
                                 "  weight_x: 2.5\n"
                                 "sensors:\n"
                                 "  gps:\n"
                                 "    sigma_m: 0.05\n"
                                 "  steer_angle.sigma_rad: 0.02\n"
                                 "reference.speed_mps: 2\n");
  Scenario s = Scenario::defaults();
  s.mergeYamlFile(path);
  EXPECT_EQ(s.getInt("nmpc.horizon"), 20);
  EXPECT_EQ(s.getDouble("nmpc.weight_x"), 2.5);
  EXPECT_EQ(s.getDouble("sensors.gps.sigma_m"), 0.05);
  EXPECT_EQ(s.getDouble("sensors.steer_angle.sigma_rad"), 0.02);
  EXPECT_EQ(s.getDouble("reference.speed_mps"), 2.0);
}

TEST_F(ScenarioFiles, PresetThenFileThenSetPrecedence) {
  const std::string path = write("scenario.yaml", "seed: 5\nnmpc:\n  horizon: 20\n");
  Scenario s = Scenario::fromPreset("mud");
  s.mergeYamlFile(path);
  s.set("nmpc.horizon=25");
  EXPECT_EQ(s.getString("soil"), "mud");    // the preset, untouched by the file
  EXPECT_EQ(s.getInt("seed"), 5);           // the file
  EXPECT_EQ(s.getInt("nmpc.horizon"), 25);  // --set over the file

  Scenario t = Scenario::fromPreset("mud");
  t.mergeYamlFile(write("hard.yaml", "soil: hard\n"));
  EXPECT_EQ(t.getString("soil"), "hard");  // the file over the preset
}

TEST_F(ScenarioFiles, FilePresetIsAppliedBeforeTheFileKeys) {
  Scenario s = Scenario::defaults();
  s.mergeYamlFile(write("a.yaml", "soil: hard\npreset: dry\nseed: 3\n"));
  EXPECT_EQ(s.getString("soil"), "hard");
  EXPECT_EQ(s.getInt("seed"), 3);

  Scenario t = Scenario::defaults();
  t.mergeYamlFile(write("b.yaml", "preset: mud\n"));
  EXPECT_EQ(t.getString("soil"), "mud");
}

TEST(Scenario, PresetsDifferFromPaperOnlyInTheirOverrides) {
  EXPECT_EQ(Scenario::fromPreset("paper").toYaml("t"), Scenario::defaults().toYaml("t"));
  for (const Preset& p : scenarioPresets()) {
    const Scenario s = Scenario::fromPreset(p.name);
    const Scenario d = Scenario::defaults();
    std::set<std::string> changed;
    for (const KeySpec& k : scenarioKeys()) {
      if (s.text(k.name) != d.text(k.name)) changed.insert(k.name);
    }
    std::set<std::string> expected;
    for (const auto& [key, value] : p.overrides) {
      expected.insert(key);
      EXPECT_EQ(s.text(key), value) << p.name;
    }
    EXPECT_EQ(changed, expected) << p.name;
  }
  EXPECT_EQ(Scenario::fromPreset("dry").getString("soil"), "dry");
  EXPECT_EQ(Scenario::fromPreset("mud").getString("soil"), "mud");
  EXPECT_EQ(Scenario::fromPreset("hard").getString("soil"), "hard");
}

// ---- Stacks ------------------------------------------------------------------------------------

// Setting `stack` applies its layer at that point: fieldtrack changes exactly its layer's keys,
// a later --set overrides the layer, and stack=paper puts the layer's keys back to the defaults.
TEST(Scenario, StackAppliesItsLayerWhereItIsSet) {
  const Scenario d = Scenario::defaults();
  EXPECT_EQ(d.getString("stack"), "paper");
  Scenario s = Scenario::defaults();
  s.set("stack=fieldtrack");
  const Preset& layer = scenarioStacks()[1];
  ASSERT_EQ(layer.name, "fieldtrack");
  std::set<std::string> changed, expected{"stack"};
  for (const KeySpec& k : scenarioKeys()) {
    if (s.text(k.name) != d.text(k.name)) changed.insert(k.name);
  }
  for (const auto& [key, value] : layer.overrides) {
    expected.insert(key);
    EXPECT_EQ(s.text(key), value);
  }
  EXPECT_EQ(changed, expected);
  EXPECT_TRUE(s.getBool("terrain_compensation.enabled"));

  s.set("terrain_compensation.enabled=false");  // after the layer: overrides it
  EXPECT_FALSE(s.getBool("terrain_compensation.enabled"));
  Scenario before = Scenario::defaults();
  before.set("terrain_compensation.enabled=false");
  before.set("stack=fieldtrack");  // before the layer: overridden by it
  EXPECT_TRUE(before.getBool("terrain_compensation.enabled"));

  s.set("stack=paper");
  EXPECT_EQ(s.toYaml("t"), d.toYaml("t"));
}

// A stack composes with a preset: no stack sets a key that a preset sets.
TEST(Scenario, StacksAndPresetsSetDisjointKeys) {
  std::set<std::string> preset_keys;
  for (const Preset& p : scenarioPresets())
    for (const auto& kv : p.overrides) preset_keys.insert(kv.first);
  for (const Preset& st : scenarioStacks())
    for (const auto& kv : st.overrides) EXPECT_EQ(preset_keys.count(kv.first), 0u) << kv.first;
  Scenario mud = Scenario::fromPreset("mud");
  mud.set("stack=fieldtrack");
  EXPECT_EQ(mud.getString("soil"), "mud");
  EXPECT_TRUE(mud.getBool("vehicle.four_wheel_drive"));
}

// A file's `stack:` goes under its other keys wherever it stands, so the resolved scenario a run
// writes replays it even where it overrode the layer.
TEST_F(ScenarioFiles, FileStackIsAppliedBeforeTheFileKeysAndRoundTrips) {
  Scenario s = Scenario::defaults();
  s.mergeYamlFile(write("a.yaml", "terrain_compensation:\n  enabled: false\nstack: fieldtrack\n"));
  EXPECT_EQ(s.getString("stack"), "fieldtrack");
  EXPECT_FALSE(s.getBool("terrain_compensation.enabled"));
  for (const auto& [key, value] : scenarioStacks()[1].overrides) {
    if (key != "terrain_compensation.enabled") {
      EXPECT_EQ(s.text(key), value) << key;
    }
  }

  const std::string yaml = s.toYaml("test");
  Scenario loaded = Scenario::defaults();
  loaded.mergeYamlFile(write("resolved.yaml", yaml));
  EXPECT_EQ(loaded.toYaml("test"), yaml);
}

TEST_F(ScenarioFiles, EmptyFileAndEmptyValuesForTextKeysAreAccepted) {
  Scenario s = Scenario::defaults();
  s.mergeYamlFile(write("empty.yaml", "# nothing but a comment\n"));
  s.mergeYamlFile(write("null.yaml", "reference:\n  file:\nnmpc:\n"));
  EXPECT_EQ(s.toYaml("t"), Scenario::defaults().toYaml("t"));
}

// ---- Errors: each names the key and, for YAML, file:line:column ---------------------------------

TEST_F(ScenarioFiles, UnknownKeyNamesFileLineColumnAndSuggestsTheNearestKey) {
  const std::string yaml =
      "plant: kinematic\nestimator: truth\ncontroller: nmpc\nseed: 1\nduration_s: 0\n"
      "soil: wet\nphysics:\n  rate_hz: 1000\nsample:\n  period_s: 0.2\n"
      "nmpc:\n  horizn: 3\n";
  EXPECT_EQ(yamlError(yaml),
            scenarioPath() + ":12:3: unknown key 'nmpc.horizn'; did you mean 'nmpc.horizon'?");
  try {
    Scenario::defaults().mergeYamlFile(scenarioPath());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "nmpc.horizn");
    EXPECT_EQ(e.where(), scenarioPath() + ":12:3");
  }
}

TEST(Scenario, DidYouMeanSuggestsNearKeysAndKeysWithTheSameLastName) {
  Scenario s = Scenario::defaults();
  EXPECT_EQ(errorOf([&] { s.set("nmpc.horizn=3"); }),
            "--set: unknown key 'nmpc.horizn'; did you mean 'nmpc.horizon'?");
  EXPECT_EQ(errorOf([&] { s.set("nmcp.horizon=3"); }),  // swapped letters cost one edit
            "--set: unknown key 'nmcp.horizon'; did you mean 'nmpc.horizon'?");
  EXPECT_EQ(errorOf([&] { s.set("nmpc.weight_z=3"); }),
            "--set: unknown key 'nmpc.weight_z'; did you mean 'nmpc.weight_x' or 'nmpc.weight_y'?");
  EXPECT_EQ(errorOf([&] { s.set("horizon=3"); }),
            "--set: unknown key 'horizon'; did you mean 'nmpc.horizon' or 'mhe.horizon'?");
  EXPECT_EQ(errorOf([&] { s.set("frobnicate=3"); }),
            "--set: unknown key 'frobnicate' ('fieldtrack keys' lists every key)");
}

TEST_F(ScenarioFiles, WrongTypeNamesKeyUnitAndWhatWasFound) {
  EXPECT_EQ(yamlError("seed: 2\nduration_s: abc\n"),
            scenarioPath() + ":2:13: key 'duration_s' expects a number (s), found 'abc'");
  EXPECT_EQ(errorOf([] { Scenario::defaults().set("duration_s=abc"); }),
            "--set: key 'duration_s' expects a number (s), found 'abc'");
}

TEST_F(ScenarioFiles, OutOfRangeNamesTheRange) {
  EXPECT_EQ(
      yamlError("nmpc:\n  horizon: 100\n"),
      scenarioPath() + ":2:12: key 'nmpc.horizon' expects an integer in [2, 60], found '100'");
  Scenario s = Scenario::defaults();
  EXPECT_EQ(errorOf([&] { s.set("actuation.period_s=0"); }),
            "--set: key 'actuation.period_s' expects a number in (0, 0.2] (s), found '0'");
  EXPECT_EQ(errorOf([&] { s.set("seed=-1"); }),
            "--set: key 'seed' expects an integer >= 0, found '-1'");
  EXPECT_EQ(errorOf([&] { s.set("seed=99999999999999999999"); }),
            "--set: key 'seed' expects an integer >= 0, found '99999999999999999999'");
  EXPECT_EQ(errorOf([&] { s.set("duration_s=1e999"); }),
            "--set: key 'duration_s' expects a number in [0, 3600] (s), found '1e999'");
  s.set("actuation.period_s=0.2");  // the closed end is inside
  EXPECT_EQ(s.getDouble("actuation.period_s"), 0.2);
}

TEST_F(ScenarioFiles, EnumValueOutsideTheChoicesListsThem) {
  EXPECT_EQ(yamlError("soil: sand\n"),
            scenarioPath() + ":1:7: key 'soil' expects one of dry|wet|mud|hard, found 'sand'");
  EXPECT_EQ(errorOf([] { Scenario::defaults().set("controller=pure-pursuit"); }),
            "--set: key 'controller' expects one of nmpc|pure_pursuit|stanley|lqr, found "
            "'pure-pursuit'; did you mean 'pure_pursuit'?");
}

TEST(Scenario, EnumChoicesAreEnforced) {
  for (const KeySpec& k : scenarioKeys()) {
    if (k.type != KeyType::kEnum) continue;
    Scenario s = Scenario::defaults();
    for (const std::string& c : k.choices) {
      s.set(k.name, c, "test");
      EXPECT_EQ(s.getString(k.name), c);
    }
    EXPECT_THROW(s.set(k.name, "not_a_choice", "test"), ScenarioError) << k.name;
    EXPECT_THROW(s.set(k.name, "", "test"), ScenarioError) << k.name;
    EXPECT_EQ(s.getString(k.name), k.choices.back());  // a rejected value changes nothing
  }
}

TEST_F(ScenarioFiles, MissingScenarioFileIsNamed) {
  const std::string path = (dir_ / "nope.yaml").string();
  EXPECT_EQ(errorOf([&] { Scenario::defaults().mergeYamlFile(path); }),
            path + ": scenario file not found");
  EXPECT_EQ(errorOf([&] { Scenario::defaults().mergeYamlFile(dir_.string()); }),
            dir_.string() + ": is a folder, not a scenario file");
}

TEST_F(ScenarioFiles, MissingReferenceFileNamesTheKey) {
  const std::string looked = (fs::absolute(dir_) / "nope.csv").string();
  EXPECT_EQ(yamlError("reference:\n  file: nope.csv\n"),
            scenarioPath() +
                ":2:9: key 'reference.file' expects an existing file, found "
                "'nope.csv' (looked for '" +
                looked + "')");
}

TEST_F(ScenarioFiles, MalformedYamlGivesTheParsersPosition) {
  EXPECT_EQ(yamlError("seed: 1\nsoil: [wet\nplant: bullet\n"),
            scenarioPath() + ":3:6: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(yamlError("seed: 1\n---\nseed: 2\n"),
            scenarioPath() + ":3:1: a scenario file holds one YAML document, found 2");
  EXPECT_EQ(yamlError("- seed\n"),
            scenarioPath() + ":1:1: expected a map of scenario keys, found a sequence");
}

// yaml-cpp 0.7's LoadAll never returns on a document that begins with a token no value begins
// with (found by the scenario_yaml fuzz target); the reader must say what is wrong instead.
TEST_F(ScenarioFiles, AStrayTokenIsMalformedYamlNotAHang) {
  EXPECT_EQ(yamlError(",n\nA"),
            scenarioPath() + ":1:1: malformed YAML: a token that cannot begin a value");
  EXPECT_EQ(yamlError("seed: 1\n---\n,\n"),
            scenarioPath() + ":3:1: malformed YAML: a token that cannot begin a value");
}

// A map aliased inside itself is a cycle; walking it overflowed the stack (found by the
// scenario_yaml fuzz target). It is an unknown key once it is nested deeper than any key.
TEST_F(ScenarioFiles, AMapAliasedInsideItselfIsAnUnknownKeyNotAStackOverflow) {
  const std::string e = yamlError("loop: &a\n  next: *a\n");
  EXPECT_EQ(e.rfind(scenarioPath() + ":", 0), 0u) << e;
  EXPECT_NE(e.find("unknown key 'loop.next"), std::string::npos) << e;
  const std::string in_section = yamlError("nmpc: &a\n  next: *a\n");
  EXPECT_NE(in_section.find("unknown key 'nmpc.next"), std::string::npos) << in_section;
}

TEST(Scenario, SetWithoutEqualsIsAnError) {
  Scenario s = Scenario::defaults();
  EXPECT_EQ(errorOf([&] { s.set("nmpc.horizon"); }),
            "--set: expected key=value, found 'nmpc.horizon'");
  EXPECT_EQ(errorOf([&] { s.set("=3"); }), "--set: expected key=value, found '=3'");
  try {
    s.set("nmpc.horizon");
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "nmpc.horizon");
  }
  EXPECT_EQ(errorOf([&] { s.set("seed=2=3"); }),  // split at the first '='
            "--set: key 'seed' expects an integer, found '2=3'");
}

TEST_F(ScenarioFiles, SequenceOrMapWhereAScalarIsExpectedNamesTheKey) {
  EXPECT_EQ(yamlError("seed: [1, 2]\n"),
            scenarioPath() + ":1:7: key 'seed' expects an integer, found a sequence");
  EXPECT_EQ(yamlError("seed:\n  value: 1\n"),
            scenarioPath() + ":2:3: key 'seed' expects an integer, found a map");
  EXPECT_EQ(yamlError("seed:\n"),
            scenarioPath() + ":1:1: key 'seed' expects an integer, found nothing");
  EXPECT_EQ(yamlError("nmpc: 5\n"),
            scenarioPath() +
                ":1:7: 'nmpc' is a section of keys (e.g. 'nmpc.steer_rate_max_degps'), "
                "not a key; found '5'");
  EXPECT_EQ(yamlError("preset: [dry]\n"),
            scenarioPath() + ":1:9: 'preset' expects a preset name, found a sequence");
}

TEST_F(ScenarioFiles, KeyGivenTwiceIsAnError) {
  EXPECT_EQ(
      yamlError("nmpc:\n  horizon: 10\nnmpc.horizon: 12\n"),
      scenarioPath() + ":3:1: 'nmpc.horizon' is given twice (first at " + scenarioPath() + ":2:3)");
}

TEST_F(ScenarioFiles, UnknownPresetListsTheValidOnes) {
  EXPECT_EQ(errorOf([] { Scenario::fromPreset("wet"); }),
            "unknown preset 'wet'; valid presets: paper, dry, mud, hard, kinematic");
  EXPECT_EQ(yamlError("preset: wet\n"),
            scenarioPath() +
                ":1:9: unknown preset 'wet'; valid presets: paper, dry, mud, hard, kinematic");
}

TEST_F(ScenarioFiles, FailedMergeLeavesTheScenarioUnchanged) {
  Scenario s = Scenario::defaults();
  const std::string path = write("bad.yaml", "preset: mud\nseed: 7\nsoil: sand\n");
  EXPECT_THROW(s.mergeYamlFile(path), ScenarioError);
  EXPECT_EQ(s.toYaml("t"), Scenario::defaults().toYaml("t"));
}

// ---- Strictness --------------------------------------------------------------------------------

TEST(Scenario, IntsMustBeIntegers) {
  Scenario s = Scenario::defaults();
  for (const char* bad : {"1.5", "1.0", "1e3", "", " 3", "3 ", "0x10", "12abc", "++3", "three"}) {
    EXPECT_EQ(errorOf([&] { s.set("nmpc.horizon", bad, "--set"); }),
              "--set: key 'nmpc.horizon' expects an integer, found '" + std::string(bad) + "'");
  }
  s.set("nmpc.horizon", "+20", "--set");
  EXPECT_EQ(s.getInt("nmpc.horizon"), 20);
}

TEST(Scenario, BoolsAreTrueOrFalseOnly) {
  Scenario s = Scenario::defaults();
  for (const char* bad : {"yes", "no", "True", "FALSE", "1", "0", "on", ""}) {
    EXPECT_EQ(
        errorOf([&] { s.set("nmpc.fixed_params", bad, "--set"); }),
        "--set: key 'nmpc.fixed_params' expects true or false, found '" + std::string(bad) + "'");
  }
  s.set("nmpc.fixed_params=true");
  EXPECT_TRUE(s.getBool("nmpc.fixed_params"));
  s.set("nmpc.fixed_params=false");
  EXPECT_FALSE(s.getBool("nmpc.fixed_params"));
}

TEST_F(ScenarioFiles, YamlBoolsAreTrueOrFalseOnly) {
  EXPECT_EQ(yamlError("nmpc:\n  fixed_params: yes\n"),
            scenarioPath() + ":2:17: key 'nmpc.fixed_params' expects true or false, found 'yes'");
}

TEST(Scenario, DoublesMustBeFiniteDecimalNumbers) {
  Scenario s = Scenario::defaults();
  for (const char* bad : {"nan", "inf", ".inf", "-inf", "1,5", "", "0x1p3", "1.5m"}) {
    EXPECT_THROW(s.set("nmpc.weight_x", bad, "--set"), ScenarioError) << bad;
  }
  for (const auto& [text, value] : std::vector<std::pair<std::string, double>>{
           {"2", 2.0}, {"+0.5", 0.5}, {".25", 0.25}, {"1e-3", 1e-3}, {"1E2", 100.0}}) {
    s.set("nmpc.weight_x", text, "--set");
    EXPECT_EQ(s.getDouble("nmpc.weight_x"), value) << text;
  }
}

// ---- The registry ------------------------------------------------------------------------------

TEST(Scenario, KeysTableListsEveryKeyWithUnitAndDefault) {
  const std::string table = Scenario::keysTable();
  for (const KeySpec& k : scenarioKeys()) {
    const std::size_t row = table.find("\n" + k.name + " ");
    ASSERT_NE(row, std::string::npos) << k.name;
    const std::string line = table.substr(row + 1, table.find('\n', row + 1) - row - 1);
    const std::string unit = k.unit.empty() ? "-" : k.unit;
    const std::string def = k.default_value.empty() ? "\"\"" : k.default_value;
    EXPECT_NE(line.find("  " + unit + "  "), std::string::npos) << line;
    EXPECT_NE(line.find("  " + def + "  "), std::string::npos) << line;
    EXPECT_TRUE(endsWith(line, "  " + k.doc)) << line;
  }
  EXPECT_NE(table.find("nmpc.horizon"), std::string::npos);
  EXPECT_NE(table.find("[2, 60]"), std::string::npos);
  EXPECT_NE(table.find("kinematic|bullet"), std::string::npos);
  for (const Preset& p : scenarioPresets()) {
    EXPECT_NE(table.find("\n  " + p.name + " "), std::string::npos) << p.name;
  }
}

TEST(Scenario, KeysTableColumnsAreAligned) {
  const std::string table = Scenario::keysTable();
  const std::size_t doc_column = table.find("DOC");
  for (const KeySpec& k : scenarioKeys()) {
    const std::size_t row = table.find("\n" + k.name + " ") + 1;
    EXPECT_EQ(table.compare(row + doc_column, k.doc.size(), k.doc), 0) << k.name;
  }
}

TEST(Scenario, RegistryIsConsistent) {
  const Scenario d = Scenario::defaults();  // throws std::logic_error on a broken table
  std::set<std::string> names;
  for (const KeySpec& k : scenarioKeys()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name << " twice";
    EXPECT_EQ(d.text(k.name), k.default_value) << k.name;
    EXPECT_FALSE(k.doc.empty()) << k.name;
    EXPECT_EQ(findScenarioKey(k.name), &k);
  }
  EXPECT_EQ(findScenarioKey("nmpc"), nullptr);
  EXPECT_EQ(findScenarioKey("no.such.key"), nullptr);
}

TEST(Scenario, DegreesOnlyInKeysNamedDegOrDegps) {
  for (const KeySpec& k : scenarioKeys()) {
    const bool named_deg = endsWith(k.name, "_deg") || endsWith(k.name, "_degps");
    const bool in_deg = k.unit.find("deg") != std::string::npos;
    EXPECT_EQ(named_deg, in_deg) << k.name << " [" << k.unit << "]";
  }
}

TEST(Scenario, GetRadiansConvertsDegreeKeysOnly) {
  const Scenario d = Scenario::defaults();
  const double pi = std::acos(-1.0);
  EXPECT_DOUBLE_EQ(d.getRadians("nmpc.steer_angle_max_deg"), 35.0 * pi / 180.0);
  EXPECT_DOUBLE_EQ(d.getRadians("nmpc.steer_rate_max_degps"), 35.0 * pi / 180.0);
  EXPECT_DOUBLE_EQ(d.getRadians("start.heading_error_deg"), 20.0 * pi / 180.0);
  EXPECT_THROW(d.getRadians("vehicle.wheelbase_m"), std::logic_error);
}

TEST(Scenario, GettingAnUnknownKeyOrTheWrongTypeIsALogicError) {
  const Scenario d = Scenario::defaults();
  EXPECT_EQ(d.getInt("seed"), 1);
  EXPECT_EQ(d.getString("plant"), "bullet");
  EXPECT_THROW(d.getDouble("seed"), std::logic_error);
  EXPECT_THROW(d.getInt("duration_s"), std::logic_error);
  EXPECT_THROW(d.getBool("plant"), std::logic_error);
  EXPECT_THROW(d.getString("nmpc.horizon"), std::logic_error);
  EXPECT_THROW(d.getDouble("no.such.key"), std::logic_error);
  EXPECT_THROW(d.text("nmpc"), std::logic_error);
}

}  // namespace
}  // namespace ft
