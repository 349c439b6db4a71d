#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scenario/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace rocket6::scenario {
namespace {

namespace fs = std::filesystem;

// The rigid body's mass parameters of a loaded scenario.
const vehicle::MassParams& MassOf(const sim::Scenario& s) {
  return std::get<dynamics::RigidBodyModel>(s.plant.vehicle).mass;
}

const char* kMinimal = R"(name: minimal
simulation:
  end_time_s: 1.0
initial:
  lat_deg: 10.0
  lon_deg: 20.0
  alt_m: 1000.0
vehicle:
  mass_kg: 2.0
  inertia_kgm2: {ixx: 1.0, iyy: 2.0, izz: 2.5}
)";

class ScenarioFile : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<testing_support::ScratchDir>();
    dir_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }
  std::unique_ptr<testing_support::ScratchDir> scratch_;
  std::string Write(const std::string& text, const std::string& name = "s.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // The message of the InputError that loading throws ("" if it loads).
  std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      LoadScenario(Write(text), sets);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(ScenarioFile, MinimalLoadsWithDefaults) {
  const LoadedScenario l = LoadScenario(Write(kMinimal), {});
  EXPECT_EQ(l.scenario.name, "minimal");
  EXPECT_EQ(l.scenario.run.step.us, 1000);
  EXPECT_EQ(l.scenario.run.end_time.us, 1000000);
  EXPECT_DOUBLE_EQ(l.scenario.plant.earth.semi_major_axis_m, 6378137.0);
  EXPECT_DOUBLE_EQ(MassOf(l.scenario).J_B_kgm2(2, 2), 2.5);
  // The effective configuration has every default filled in.
  EXPECT_DOUBLE_EQ(l.effective["earth"]["gm_m3ps2"].as<double>(), 3.986004418e14);
  EXPECT_EQ(l.effective["atmosphere"]["model"].as<std::string>(), "us76");
  EXPECT_DOUBLE_EQ(l.effective["simulation"]["record_period_s"].as<double>(), 0.1);
}

TEST_F(ScenarioFile, EffectiveConfigurationLoadsBackToTheSameScenario) {
  const LoadedScenario a =
      LoadScenario(Write(kMinimal), {"wind.model=constant", "wind.ned_mps=[1, 2, 0.5]"});
  const LoadedScenario b = LoadScenario(Write(EmitYaml(a.effective), "eff.yaml"), {});
  EXPECT_EQ(EmitYaml(a.effective), EmitYaml(b.effective));
  EXPECT_DOUBLE_EQ(b.scenario.plant.wind.v_WE_D_mps.y(), 2.0);
}

TEST_F(ScenarioFile, MisspelledKeyIsRejectedWithItsLineAndASuggestion) {
  std::string text = kMinimal;
  text.replace(text.find("mass_kg"), 7, "mas_kg");
  const std::string msg = ErrorOf(text);
  // "mas_kg" stands on line 9, column 3 of the file.
  EXPECT_NE(msg.find("s.yaml:9:3: vehicle.mas_kg: unknown key 'mas_kg' (did you mean 'mass_kg'?); "
                     "'mass_kg' is "
                     "required: expected a number in (0, 1e+09] (kg)"),
            std::string::npos)
      << msg;
}

TEST_F(ScenarioFile, WrongTypeOutOfRangeAndMissingKeysNameFileLineAndExpectation) {
  std::string text = kMinimal;
  text.replace(text.find("2.0\n  inertia"), 3, "two");
  EXPECT_NE(
      ErrorOf(text).find(":9:12: vehicle.mass_kg: expected a number in (0, 1e+09] (kg), got 'two'"),
      std::string::npos)
      << ErrorOf(text);

  text = kMinimal;
  text.replace(text.find("10.0"), 4, "95.0");
  EXPECT_NE(ErrorOf(text).find(":5:12: initial.lat_deg: value 95.0 out of range: expected in "
                               "[-90, 90] (deg)"),
            std::string::npos)
      << ErrorOf(text);

  text = kMinimal;
  text.erase(text.find("  alt_m: 1000.0\n"), 16);
  EXPECT_NE(ErrorOf(text).find("initial.alt_m: missing required key 'alt_m'"), std::string::npos)
      << ErrorOf(text);

  EXPECT_NE(ErrorOf(std::string(kMinimal) + "extra: 1\n").find(":11:1: extra: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "name: again\n").find("duplicate key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: [unclosed\n").find("YAML syntax error"), std::string::npos);
}

TEST_F(ScenarioFile, StepsAndPeriodsMustFitTheIntegerClock) {
  EXPECT_NE(ErrorOf(kMinimal, {"simulation.step_s=0.0000005"}).find("whole number of microseconds"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"simulation.record_period_s=0.0015"})
                .find("not a whole multiple of step_s"),
            std::string::npos);
}

TEST_F(ScenarioFile, SetOverridesAreValidatedLikeTheFileAndNamedInErrors) {
  const LoadedScenario l =
      LoadScenario(Write(kMinimal), {"vehicle.mass_kg=5", "earth.rotating=false"});
  EXPECT_DOUBLE_EQ(MassOf(l.scenario).mass_kg, 5.0);
  EXPECT_DOUBLE_EQ(l.scenario.plant.earth.omega_radps, 0.0);
  EXPECT_EQ(
      ErrorOf(kMinimal, {"vehicle.mass_kg=-1"}),
      "--set vehicle.mass_kg=-1: vehicle.mass_kg: value -1 out of range: expected in (0, 1e+09] "
      "(kg)");
  EXPECT_NE(ErrorOf(kMinimal, {"vehicle.mas_kg=3"})
                .find("--set vehicle.mas_kg=3: vehicle.mas_kg: "
                      "unknown key 'mas_kg' (did you mean "
                      "'mass_kg'?)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal, {"vehicle.mass_kg"}).find("expected --set path.to.key=value"),
            std::string::npos);
}

TEST_F(ScenarioFile, WindTableFileIsReadAndCheckedRelativeToTheScenario) {
  Write("alt_m,north_mps,east_mps,down_mps\n0,0,5,0\n10000,0,25,0\n", "wind.csv");
  const LoadedScenario l =
      LoadScenario(Write(kMinimal), {"wind.model=table", "wind.file=wind.csv"});
  EXPECT_DOUBLE_EQ(l.scenario.plant.wind.east_mps.Eval(5000.0), 15.0);

  EXPECT_NE(ErrorOf(kMinimal, {"wind.model=table", "wind.file=nope.csv"}).find("file not found"),
            std::string::npos);
  Write("alt_m,north_mps,east_mps,down_mps\n0,0,5,0\n0,0,25,x\n", "bad.csv");
  EXPECT_NE(ErrorOf(kMinimal, {"wind.model=table", "wind.file=bad.csv"})
                .find("bad.csv:3: down_mps: expected a finite number, got 'x'"),
            std::string::npos);
  Write("alt_m,north_mps,east_mps,down_mps\n10,0,5,0\n0,0,25,0\n", "dec.csv");
  EXPECT_NE(ErrorOf(kMinimal, {"wind.model=table", "wind.file=dec.csv"}).find("increase strictly"),
            std::string::npos);
}

TEST_F(ScenarioFile, UnphysicalInertiaIsRejected) {
  // Izz > Ixx + Iyy violates the triangle inequality.
  EXPECT_NE(ErrorOf(kMinimal, {"vehicle.inertia_kgm2.izz=4"}).find("not a physical inertia tensor"),
            std::string::npos);
}

// Every key a shipped scenario can use is documented in docs/scenarios.md.
TEST(ScenarioDocs, EveryKnownKeyOfTheShippedScenariosIsDocumented) {
  const fs::path root(ROCKET6_SOURCE_DIR);
  std::ifstream doc(root / "docs" / "scenarios.md");
  ASSERT_TRUE(doc) << "docs/scenarios.md missing";
  std::stringstream ss;
  ss << doc.rdbuf();
  const std::string text = ss.str();
  int scenarios = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenarios;
    // The keys read, not a flight: no ascent design.
    const LoadedScenario l =
        LoadScenario(entry.path().string(), {}, {.run_seed = {}, .design_ascent = false});
    for (const auto& indexed : l.known_keys) {
      // List entries are documented once, as "stages[].key".
      const std::string key = std::regex_replace(indexed, std::regex("\\[[0-9]+\\]"), "[]");
      EXPECT_NE(text.find("`" + key + "`"), std::string::npos)
          << key << " (from " << entry.path() << ") is not documented in docs/scenarios.md";
    }
  }
  EXPECT_GE(scenarios, 5);
}

// Where data files are found (docs/scenarios.md): the scenario's folder first, then its
// data_path, then rocket6's data/; the effective scenario names each by its absolute path.
TEST(DataPath, ScenarioFolderThenDataPathThenShippedData) {
  const testing_support::ScratchDir scratch;
  const fs::path src(ROCKET6_SOURCE_DIR);
  std::ifstream in(src / "scenarios/slv_ballistic.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string file = scratch.Write("study/ballistic.yaml", text);
  const auto deck = [](const std::string& f, const std::vector<std::string>& overrides) {
    return fs::path(LoadScenario(f, overrides).effective["vehicle"]["aero_deck"].as<std::string>());
  };
  // Alone in its folder: the shipped deck.
  EXPECT_EQ(deck(file, {}), fs::absolute(src / "data/slv/aero_deck.yaml").lexically_normal());
  // A data_path directory that has it comes first.
  fs::create_directories(scratch / "mydata/slv");
  fs::copy_file(src / "data/slv/aero_deck.yaml", scratch / "mydata/slv/aero_deck.yaml");
  EXPECT_EQ(deck(file, {"data_path=[../mydata]"}),
            fs::absolute(scratch / "mydata/slv/aero_deck.yaml").lexically_normal());
  // The scenario's own folder comes before both.
  fs::create_directories(scratch / "study/slv");
  fs::copy_file(src / "data/slv/aero_deck.yaml", scratch / "study/slv/aero_deck.yaml");
  EXPECT_EQ(deck(file, {"data_path=[../mydata]"}),
            fs::absolute(scratch / "study/slv/aero_deck.yaml").lexically_normal());
  // The effective scenario lists data_path absolute.
  const LoadedScenario s = LoadScenario(file, {"data_path=[../mydata]"});
  EXPECT_EQ(fs::path(s.effective["data_path"][0].as<std::string>()),
            fs::absolute(scratch / "mydata").lexically_normal());
}

}  // namespace
}  // namespace rocket6::scenario
