// The checks behind the campaign commands' promise (issue 28): campaign.json read field by
// field, the data files' digests, where a replay or merge may write, and run tables that are
// not regular files refused without blocking.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "mc/campaign.hpp"
#include "mc/run_table.hpp"
#include "output/output_place.hpp"
#include "scenario/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace rocket6 {
namespace {
namespace fs = std::filesystem;

class CampaignPromise : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = scratch_.path() / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // The message of the InputError `f` throws, or "" when it throws none.
  template <typename F>
  static std::string Refusal(F&& f) {
    try {
      f();
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  }
  testing_support::ScratchDir scratch_;
};

constexpr const char* kShardJson = R"({"scenario": "s.yaml", "overrides": ["a=1"],
  "master_seed": 7, "runs": 6, "scenario_fingerprint": "abc",
  "shard": {"index": 1, "count": 2, "first_run": 3, "end_run": 6},
  "data_files": [{"file": "/d/w.yaml", "fnv1a64": "00ff"}]})";

TEST_F(CampaignPromise, ReadsAShardsCampaignJson) {
  const mc::CampaignFile c = mc::ReadCampaignFile(Write("campaign.json", kShardJson), "why");
  EXPECT_EQ(c.master_seed, 7u);
  EXPECT_EQ(c.runs, 6);
  ASSERT_TRUE(c.shard.has_value());
  EXPECT_EQ(c.shard->count, 2);
  EXPECT_EQ(c.range.begin, 3);
  EXPECT_EQ(c.range.end, 6);
  ASSERT_TRUE(c.data_files.has_value());
  EXPECT_EQ(c.data_files->at(0).fnv1a64, "00ff");
  EXPECT_EQ(c.overrides, std::vector<std::string>{"a=1"});
}

// Each damaged field (the issue's probes) is named, with what was expected; none is a raw
// nlohmann message, a division by zero (shard.count 0) or a range of negative runs.
TEST_F(CampaignPromise, NamesTheDamagedFieldAndWhatWasExpected) {
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {R"("first_run": 3)", R"("first_run": "x")",
       "shard.first_run: is \"x\", expected a whole number from 0 to 6: why"},
      {R"("master_seed": 7)", R"("master_seed": 7, "physics": 5)",
       "physics: is 5, expected \"original\" or \"rocket6\": why"},
      {R"("runs": 6)", R"("runs": -5)", "runs: is -5, expected a whole number from 1 to 100000000"},
      {R"("runs": 6)", R"("runs": 9e18)", "runs: is 9e+18, expected a whole number from 1 to"},
      {R"("count": 2)", R"("count": 0)", "shard.count: is 0, expected a whole number from 1 to 6"},
      {R"("count": 2)", R"("count": -1)", "shard.count: is -1, expected a whole number"},
      {R"("index": 1)", R"("index": 2)", "shard.index: is 2, expected a whole number from 0 to 1"},
      {R"("end_run": 6)", R"("end_run": 5)", "shard.end_run: is 5, expected 6 (shard 1 of 2"},
      {R"("master_seed": 7)", R"("master_seed": -7)", "master_seed: is -7, expected a whole"},
      {R"("overrides": ["a=1"])", R"("overrides": [1])", "overrides: holds 1, expected text"},
      {R"("scenario_fingerprint": "abc")", R"("scenario_fingerprint": 1)",
       "scenario_fingerprint: is 1, expected text"},
      {R"("fnv1a64": "00ff")", R"("fnv": "00ff")", "data_files: holds {\"file\":"},
  };
  for (const Case& k : cases) {
    std::string text = kShardJson;
    const auto at = text.find(k.from);
    ASSERT_NE(at, std::string::npos) << k.from;
    text.replace(at, k.from.size(), k.to);
    const std::string file = Write("campaign.json", text);
    const std::string message = Refusal([&] { mc::ReadCampaignFile(file, "why"); });
    EXPECT_NE(message.find(file + ": " + k.message), std::string::npos)
        << k.to << " gave: " << message;
    EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
  }
}

TEST_F(CampaignPromise, RefusesAMissingFileTextThatIsNotJsonAndAFifo) {
  const std::string missing = (scratch_.path() / "none.json").string();
  EXPECT_EQ(Refusal([&] { mc::ReadCampaignFile(missing, "why"); }), missing + ": missing: why");
  const std::string bad = Write("bad.json", "{\"runs\": ");
  EXPECT_NE(Refusal([&] { mc::ReadCampaignFile(bad, "why"); }).find(bad + ": not valid JSON"),
            std::string::npos);
  // A FIFO nobody writes into: read, it would block this test forever.
  const std::string fifo = (scratch_.path() / "fifo.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(Refusal([&] { mc::ReadCampaignFile(fifo, "why"); }).find("FIFO"), std::string::npos);
  EXPECT_NE(Refusal([&] { mc::RunTableReader reader(fifo); }).find(fifo + ": is not a regular"),
            std::string::npos);
}

// Data files compared by contents, whatever their names and order (a campaign resumed from
// another directory names them by other paths); a changed one is named.
TEST_F(CampaignPromise, DataFilesComparedByContents) {
  const std::vector<mc::DataFileDigest> recorded = {{"/a/w.yaml", "11"}, {"/a/aero.yaml", "22"}};
  EXPECT_NO_THROW(
      mc::CheckDataFiles(recorded, {{"b/aero.yaml", "22"}, {"b/w.yaml", "11"}}, "c.json", "why"));
  EXPECT_EQ(Refusal([&] {
              mc::CheckDataFiles(recorded, {{"/a/aero.yaml", "22"}, {"/a/w.yaml", "33"}}, "c.json",
                                 "why");
            }),
            "/a/w.yaml: this data file of the scenario changed since the campaign flew (its "
            "contents are not those c.json records): why");
  EXPECT_NE(Refusal([&] {
              mc::CheckDataFiles(recorded, {{"/a/w.yaml", "11"}}, "c.json", "why");
            })
                .find("c.json: the scenario or its data files changed (it reads 1 data files, "
                      "the campaign read 2)"),
            std::string::npos);
  // The same file twice in the campaign is not matched by one file now.
  EXPECT_NE(
      Refusal([&] {
        mc::CheckDataFiles({{"x", "11"}, {"y", "11"}}, {{"x", "11"}, {"z", "22"}}, "c.json", "why");
      }),
      "");
}

// The digests are of the bytes: an edit of the weather table the SLV scenario names (the
// issue's probe) changes its digest, and CheckDataFiles names the file.
TEST_F(CampaignPromise, DigestsSeeAnEditOfTheWeatherTable) {
  const fs::path dir = scratch_.path();
  fs::copy_file(fs::path(ROCKET6_SOURCE_DIR) / "scenarios/slv_insertion_mc.yaml", dir / "mc.yaml");
  fs::copy(fs::path(ROCKET6_SOURCE_DIR) / "data/slv", dir / "slv", fs::copy_options::recursive);
  const auto load = [&] {
    // The files read, not a flight: no ascent design.
    return scenario::ScenarioTemplate::FromFile(
        (dir / "mc.yaml").string(), {}, {.tables = {}, .design_ascent = false, .data_dir = {}});
  };
  const std::vector<mc::DataFileDigest> before = mc::DataFileDigests(load());
  const std::string weather = (dir / "slv/weather_wallops.yaml").string();
  bool names_weather = false;
  for (const auto& d : before) names_weather = names_weather || d.file == weather;
  ASSERT_TRUE(names_weather) << "the scenario does not read " << weather;
  EXPECT_NO_THROW(mc::CheckDataFiles(before, mc::DataFileDigests(load()), "c.json", "why"));
  std::ofstream(weather, std::ios::app) << "# edited\n";
  EXPECT_NE(Refusal([&] {
              mc::CheckDataFiles(before, mc::DataFileDigests(load()), "c.json", "why");
            }).find(weather + ": this data file of the scenario changed"),
            std::string::npos);
}

TEST_F(CampaignPromise, PathWithinResolvesLinksDotsAndTrailingSlashes) {
  const fs::path c = scratch_.path() / "c10";
  fs::create_directories(c / "traces");
  fs::create_symlink(c, scratch_.path() / "link");
  EXPECT_TRUE(output::PathWithin(c.string(), c.string()));
  EXPECT_TRUE(output::PathWithin(c.string() + "/", c.string()));
  EXPECT_TRUE(output::PathWithin((c / "." / "x" / "..").string(), c.string()));
  EXPECT_TRUE(output::PathWithin((scratch_.path() / "link" / "sub").string(), c.string()));
  EXPECT_TRUE(
      output::PathWithin((c / "new" / "deeper").string(), (scratch_.path() / "link/").string()));
  EXPECT_FALSE(output::PathWithin((scratch_.path() / "c10_run1").string(), c.string()));
  EXPECT_FALSE(output::PathWithin((scratch_.path() / "c1").string(), c.string()));
  EXPECT_FALSE(output::PathWithin(scratch_.path().string(), c.string()));
}

}  // namespace
}  // namespace rocket6
