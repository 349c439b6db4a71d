// The original's input decks (../shared/reference/rocket6g) translated into scenarios
// (cadac/cadac_deck.hpp): the insertion deck flies exactly the native scenario, the other decks
// fly to their end, and a misspelled variable is refused at its line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cadac/cadac_deck.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "sanitized.hpp"
#include "scratch_dir.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::cadac {
using config::WriteTextFile;
using scenario::LoadedScenario;
using scenario::LoadScenario;
using scenario::LoadTableFile;
using scenario::ParseTableFile;
using scenario::TableSet;
namespace {

namespace fs = std::filesystem;

std::string SharedDeck(const std::string& name) {
  const fs::path p = fs::path(ROCKET6_SHARED_DIR) / "reference" / "rocket6g" / name;
  return fs::is_regular_file(p) ? p.string() : std::string();
}

#define REQUIRE_SHARED_DECK(var, name)                                                     \
  const std::string var = SharedDeck(name);                                                \
  if (var.empty()) {                                                                       \
    GTEST_SKIP() << "reference deck " << name << " not found under " << ROCKET6_SHARED_DIR \
                 << "/reference/rocket6g (set -DROCKET6_SHARED_DIR=...)";                  \
  }

CadacImportOptions Options() {
  CadacImportOptions o;
  o.data_dir = std::string(ROCKET6_SOURCE_DIR) + "/data";
  return o;
}

// A deck translated for rocket6's own physics (`--physics rocket6`) instead of the original's.
CadacImportOptions Rocket6Physics() {
  CadacImportOptions o = Options();
  o.rocket6_physics = true;
  return o;
}

std::string ReadAll(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A copy of a deck with one text replaced, in the test's own directory `dir`, beside copies of
// the weather and aero decks it names (a deck's data files are found beside it).
std::string EditedDeck(const testing_support::ScratchDir& dir, const std::string& deck,
                       const std::string& from, const std::string& to, const std::string& name) {
  std::string text = ReadAll(deck);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  for (const char* data : {"weather_deck_Wallops.asc", "aero_deck_SLV.asc"}) {
    dir.Write(data, ReadAll((fs::path(deck).parent_path() / data).string()));
  }
  return dir.Write(name, text);
}

sim::Insertion Fly(const sim::Scenario& s) {
  sim::VehicleSim sim(s, nullptr);
  sim.RunToEnd();
  EXPECT_EQ(sim.status(), sim::RunStatus::kCompleted) << sim.failure_reason();
  EXPECT_TRUE(sim.insertion().has_value());
  return sim.insertion().value_or(sim::Insertion{});
}

// The insertion of a translated deck against its native scenario, to 1e-9 in every field.
void ExpectSameInsertion(const sim::Insertion& a, const sim::Insertion& b) {
  EXPECT_NEAR(a.time_s, b.time_s, 1e-9);
  EXPECT_NEAR(a.radius_error_m, b.radius_error_m, 1e-9);
  EXPECT_NEAR(a.speed_error_mps, b.speed_error_mps, 1e-9);
  EXPECT_NEAR(a.flight_path_angle_error_deg, b.flight_path_angle_error_deg, 1e-9);
  EXPECT_NEAR(a.fuel_remaining_kg, b.fuel_remaining_kg, 1e-9);
  EXPECT_NEAR(a.nav_position_error_m, b.nav_position_error_m, 1e-9);
}

// The deck with its weather (mair 212: the weather deck's atmosphere and wind, Dryden
// turbulence), which the deck as shipped has off (mair 0, MODELS.md 5.1), and the native
// scenario of the same weather and seed (1234, from MONTE) both insert. Until issue 29 they
// were one flight to the last bit; the native scenario now flies its designed gravity turn.
TEST(CadacInputDeck, InsertionDeckWithRocket6PhysicsAndTheNativeScenarioInsert) {
  REQUIRE_SHARED_DECK(deck, "input_insertion.asc");
  const testing_support::ScratchDir dir;
  const std::string weather =
      EditedDeck(dir, deck, "mair  0 ", "mair  212 ", "input_insertion_mair212.asc");
  const CadacDeck imported = ImportCadacDeck(weather, Rocket6Physics());
  ASSERT_EQ(imported.vehicles.size(), 1u);
  EXPECT_EQ(imported.monte_runs, 1);
  EXPECT_EQ(imported.monte_seed, 1234u);
  const LoadedScenario from_deck =
      LoadCadacScenario(imported, 0, testing_support::FastUnderSanitizers({}));
  const LoadedScenario native =
      LoadScenario(std::string(ROCKET6_SOURCE_DIR) + "/scenarios/slv_insertion.yaml",
                   testing_support::FastUnderSanitizers({}));
  EXPECT_EQ(from_deck.scenario.run.seed, native.scenario.run.seed);
  // The deck keeps its pitch program (-0.38 g, docs/deviations.md 24) where the native
  // scenario flies its designed gravity turn (issue 29): both insert inside the tolerances.
  for (const LoadedScenario* l : {&from_deck, &native}) {
    const sim::Insertion in = Fly(l->scenario);
    const auto& tol = l->scenario.guidance.tolerance;
    EXPECT_LE(std::abs(in.radius_error_m), tol.radius_m);
    EXPECT_LE(std::abs(in.speed_error_mps), tol.speed_mps);
    EXPECT_LE(std::abs(in.flight_path_angle_error_deg), tol.flight_path_angle_deg);
  }
}

// The deck as shipped (no weather) flies its native twin, slv_insertion_sensors.yaml, to the
// last bit, and the translation says where it replaces the deck's values (docs/deviations.md
// 23 and 24).
TEST(CadacInputDeck, InsertionDeckWithRocket6PhysicsFliesItsNativeTwin) {
  REQUIRE_SHARED_DECK(deck, "input_insertion.asc");
  const CadacDeck imported = ImportCadacDeck(deck, Rocket6Physics());
  const std::string& yaml = imported.vehicles.at(0).yaml;
  EXPECT_NE(yaml.find("ancomx -0.15 g is REPLACED by -0.38 g"), std::string::npos);
  EXPECT_NE(yaml.find("docs/deviations.md 24"), std::string::npos);
  EXPECT_NE(yaml.find("docs/deviations.md 23"), std::string::npos);
  EXPECT_NE(yaml.find("model: us76"), std::string::npos);
  const sim::Insertion in =
      Fly(LoadCadacScenario(imported, 0, testing_support::FastUnderSanitizers({})).scenario);
  const sim::Insertion native =
      Fly(LoadScenario(std::string(ROCKET6_SOURCE_DIR) + "/scenarios/slv_insertion_sensors.yaml",
                       testing_support::FastUnderSanitizers({}))
              .scenario);
  ExpectSameInsertion(in, native);
}

TEST(CadacInputDeck, BallisticDeckFliesToTheGround) {
  REQUIRE_SHARED_DECK(deck, "input_ballistic.asc");
  const CadacDeck imported = ImportCadacDeck(deck, Options());
  const LoadedScenario loaded =
      LoadCadacScenario(imported, 0, testing_support::FastUnderSanitizers({}));
  sim::VehicleSim sim(loaded.scenario, nullptr);
  sim.RunToEnd();
  EXPECT_EQ(sim.status(), sim::RunStatus::kCompleted) << sim.failure_reason();
  EXPECT_TRUE(sim.insertion().has_value());
  ASSERT_FALSE(sim.events().empty());
  EXPECT_EQ(sim.events().back().name, "ground_impact");
  // mrcs_moment 23 (incidence hold) is not modelled: a warning says what is flown instead.
  bool warned = false;
  for (const auto& w : imported.warnings) warned |= w.find("mrcs_moment 23") != std::string::npos;
  EXPECT_TRUE(warned);
}

// Three vehicles, differing in the GPS filter's process-noise factor factq (0, 9, -0.9).
TEST(CadacInputDeck, SensitivityDeckFliesEachVehicle) {
  REQUIRE_SHARED_DECK(deck, "input_insertion_sensitivity.asc");
  const CadacDeck imported = ImportCadacDeck(deck, Options());
  ASSERT_EQ(imported.vehicles.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const LoadedScenario loaded =
        LoadCadacScenario(imported, k, testing_support::FastUnderSanitizers({}));
    EXPECT_FALSE(loaded.scenario.navigation.star_tracker.enabled);
    const sim::Insertion in = Fly(loaded.scenario);
    EXPECT_GT(in.time_s, 180.0) << "vehicle " << k + 1;
  }
}

TEST(CadacInputDeck, MisspelledVariableNamesFileLineAndClosestName) {
  REQUIRE_SHARED_DECK(deck, "input_insertion.asc");
  const testing_support::ScratchDir dir;
  const std::string bad = EditedDeck(dir, deck, "refa  3.243", "refaa  3.243", "misspelled.asc");
  try {
    ImportCadacDeck(bad, Options());
    FAIL() << "a misspelled variable was accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where().file, bad);
    EXPECT_EQ(e.where().line, 61);
    EXPECT_NE(std::string(e.what()).find(bad + ":61: refaa: unknown ROCKET6 variable 'refaa' "
                                               "(did you mean 'refa'?)"),
              std::string::npos)
        << e.what();
  }
  // --lenient: a warning, and then the missing refa is the error.
  CadacImportOptions lenient = Options();
  lenient.lenient = true;
  try {
    ImportCadacDeck(bad, lenient);
    FAIL() << "refa is required";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 'refa'"), std::string::npos) << e.what();
  }
}

// A value the loader refuses is reported at the deck's line, not the translation's.
TEST(CadacInputDeck, LoaderErrorsPointAtTheDeckLine) {
  REQUIRE_SHARED_DECK(deck, "input_insertion.asc");
  const testing_support::ScratchDir dir;
  const std::string bad = EditedDeck(dir, deck, "refa  3.243", "refa  -3.243", "negative_area.asc");
  const CadacDeck imported = ImportCadacDeck(bad, Options());
  try {
    LoadCadacScenario(imported, 0, testing_support::FastUnderSanitizers({}));
    FAIL() << "a negative area was accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where().file, bad);
    EXPECT_EQ(e.where().line, 61);
    EXPECT_EQ(e.where().key, "vehicle.ref_area_m2");
  }
}

TEST(CadacInputDeck, DetectsDecksByExtensionOrTitle) {
  const testing_support::ScratchDir dir;
  dir.Write("deck.txt", "TITLE a deck\n");
  dir.Write("scenario.yaml", "name: x\n");
  EXPECT_TRUE(IsCadacDeck((dir / "deck.txt").string()));
  EXPECT_TRUE(IsCadacDeck((dir / "whatever.asc").string()));
  EXPECT_FALSE(IsCadacDeck((dir / "scenario.yaml").string()));
}

}  // namespace
}  // namespace rocket6::cadac
