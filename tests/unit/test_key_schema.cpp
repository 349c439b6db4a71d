// rocket6 keys' table held to the loader: the schema walk reaches every key the loader asks
// of the shipped scenarios with the loader's own unit, default and range; every key it reaches
// has a line of meaning and no meaning names a key it never reaches; docs/scenarios.md
// documents each.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "scenario/key_schema.hpp"
#include "scenario/scenario_loader.hpp"

namespace rocket6::scenario {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot(ROCKET6_SOURCE_DIR);

const std::map<std::string, config::KeySpec>& Walked() {
  static const auto keys = WalkKeys((kRoot / "scenarios").string());
  return keys;
}

// Every alternative of a merged field ("a | b") is one of the walk's.
bool Covers(const std::string& merged, const std::string& one) {
  return merged == one || ("| " + merged + " |").find("| " + one + " |") != std::string::npos;
}

TEST(KeySchema, WalkHasEveryKeyOfEveryShippedScenarioWithTheLoadersSpec) {
  int scenarios = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenarios;
    const LoadedScenario l =
        LoadScenario(entry.path().string(), {}, {.run_seed = {}, .design_ascent = false});
    for (const auto& key : l.known_keys) {
      EXPECT_EQ(Walked().count(config::SchemaPath(key)), 1u) << key;
    }
    for (const auto& [path, spec] : l.key_specs) {
      const auto it = Walked().find(path);
      ASSERT_NE(it, Walked().end()) << path;
      EXPECT_TRUE(Covers(it->second.unit, spec.unit)) << path << ": " << it->second.unit;
      EXPECT_TRUE(Covers(it->second.default_text, spec.default_text))
          << path << ": " << it->second.default_text << " vs " << spec.default_text;
      EXPECT_TRUE(Covers(it->second.allowed, spec.allowed)) << path << ": " << it->second.allowed;
    }
  }
  EXPECT_GE(scenarios, 5);
}

TEST(KeySchema, EveryWalkedKeyHasAMeaningAndNoMeaningIsStale) {
  const auto meanings = KeyMeanings();
  EXPECT_TRUE(
      std::is_sorted(meanings.begin(), meanings.end(),
                     [](const KeyMeaning& a, const KeyMeaning& b) { return a.path < b.path; }));
  for (const auto& row : KeysUnder(Walked(), "")) {
    EXPECT_FALSE(row.meaning.empty()) << row.path << " has no line in key_meanings.cpp";
    EXPECT_FALSE(row.spec.kind.empty()) << row.path << " is only declared on the walk, never read";
  }
  for (const KeyMeaning& m : meanings) {
    EXPECT_EQ(Walked().count(std::string(m.path)), 1u)
        << m.path << " (key_meanings.cpp) is a key the loader never asks on the walk";
  }
}

TEST(KeySchema, EveryWalkedKeyIsDocumented) {
  std::ifstream doc(kRoot / "docs" / "scenarios.md");
  std::stringstream ss;
  ss << doc.rdbuf();
  const std::string text = ss.str();
  for (const auto& [path, spec] : Walked()) {
    EXPECT_NE(text.find("`" + path + "`"), std::string::npos)
        << path << " is not documented in docs/scenarios.md";
  }
}

TEST(KeySchema, PrefixSelectsAndAnUnknownOneNamesTheClosestKey) {
  const auto rows = KeysUnder(Walked(), "guidance.target.");
  ASSERT_FALSE(rows.empty());
  for (const auto& r : rows) EXPECT_EQ(r.path.rfind("guidance.target.", 0), 0u) << r.path;
  const auto it = std::find_if(rows.begin(), rows.end(), [](const KeyRow& r) {
    return r.path == "guidance.target.inclination_deg";
  });
  ASSERT_NE(it, rows.end());
  EXPECT_EQ(it->spec.unit, "deg");
  try {
    KeysUnder(Walked(), "guidanse.");
    FAIL() << "an unknown prefix was listed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no scenario key starts with 'guidanse.'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("'guidance"), std::string::npos) << e.what();
  }
}

TEST(KeySchema, SchemaPathDropsListIndices) {
  EXPECT_EQ(config::SchemaPath("vehicle.stages[12].thrust_curve[0].time_s"),
            "vehicle.stages[].thrust_curve[].time_s");
  EXPECT_EQ(config::SchemaPath("a[b].c"), "a[b].c");
}

}  // namespace
}  // namespace rocket6::scenario
