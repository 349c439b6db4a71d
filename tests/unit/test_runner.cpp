// The runner layer: a scenario template is loaded once and every run is sampled from it
// without reading a file again; samples and flights are pure functions of (template, seed),
// from any thread; the sinks (a trace file, memory) see the same flight.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runner/runner.hpp"
#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace rocket6::runner {
namespace {

namespace fs = std::filesystem;

const std::string kSource = ROCKET6_SOURCE_DIR;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What a sampled run is, as text: its effective configuration and its draws.
std::string Describe(const scenario::LoadedScenario& run) {
  std::string s = scenario::EmitYaml(run.effective);
  for (const auto& d : run.dispersed) s += d.key + "=" + std::to_string(d.value) + "\n";
  return s;
}

// The Monte Carlo scenario in the test's own directory `scratch`, with copies of its data files.
fs::path CopyMcScenario(const testing_support::ScratchDir& scratch) {
  const fs::path dir = scratch / "campaign";
  fs::create_directories(dir / "data");
  for (const char* f : {"aero_deck.yaml", "weather_wallops.yaml"}) {
    fs::copy_file(fs::path(kSource) / "data/slv" / f, dir / "data" / f,
                  fs::copy_options::overwrite_existing);
  }
  std::string text = ReadText(fs::path(kSource) / "scenarios/slv_insertion_mc.yaml");
  // Its own copies, beside it, rather than the shipped data/ along the data path.
  for (std::size_t at; (at = text.find(": slv/")) != std::string::npos;) {
    text.replace(at, 6, ": data/");
  }
  std::ofstream(dir / "mc.yaml") << text;
  return dir;
}

TEST(ScenarioTemplate, SamplesWithoutReadingItsFilesAgain) {
  const testing_support::ScratchDir scratch;
  const fs::path dir = CopyMcScenario(scratch);
  // Samples, not flights: no ascent design.
  const auto t = scenario::ScenarioTemplate::FromFile(
      (dir / "mc.yaml").string(), {}, {.tables = {}, .design_ascent = false, .data_dir = {}});
  const std::string before = Describe(t.Sample(RunSeed(1234, 7)));
  ASSERT_FALSE(t.dispersions().empty());
  // The scenario and every data file it names are gone: a sample needs none of them...
  fs::remove(dir / "mc.yaml");
  fs::remove(dir / "data/weather_wallops.yaml");
  fs::remove(dir / "data/aero_deck.yaml");
  fs::remove_all(dir);
  const std::string after = Describe(t.Sample(RunSeed(1234, 7)));
  EXPECT_EQ(before, after);
  // ...and a fresh load of the same text would fail.
  EXPECT_THROW(scenario::ScenarioTemplate::FromFile((dir / "mc.yaml").string(), {}),
               core::InputError);
}

TEST(ScenarioTemplate, SamplesFromTwoThreadsEqualSerialOnes) {
  const auto t = scenario::ScenarioTemplate::FromFile(
      kSource + "/scenarios/slv_insertion_mc.yaml", {"simulation.end_time_s=1"},
      {.tables = {}, .design_ascent = false, .data_dir = {}});
  constexpr int kRuns = 12;
  std::vector<std::string> serial(kRuns), threaded(kRuns);
  for (int k = 0; k < kRuns; ++k) serial[k] = Describe(t.Sample(RunSeed(99, k)));
  auto work = [&](int first) {
    for (int k = first; k < kRuns; k += 2) threaded[k] = Describe(t.Sample(RunSeed(99, k)));
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(serial, threaded);
  EXPECT_NE(serial[0], serial[1]);  // the draws differ between runs
}

TEST(ScenarioTemplate, NominalIsTheMeansAndTheSimulationSeed) {
  const auto t = scenario::ScenarioTemplate::FromFile(
      kSource + "/scenarios/slv_insertion_mc.yaml", {"simulation.seed=77"},
      {.tables = {}, .design_ascent = false, .data_dir = {}});
  const scenario::LoadedScenario nominal = t.Sample(std::nullopt);
  EXPECT_EQ(nominal.scenario.run.seed, 77u);
  ASSERT_EQ(nominal.dispersed.size(), t.dispersions().size());
  for (std::size_t k = 0; k < nominal.dispersed.size(); ++k) {
    EXPECT_EQ(nominal.dispersed[k].key, t.dispersions()[k].key);
    EXPECT_EQ(nominal.dispersed[k].value, t.dispersions()[k].distribution.Mean());
  }
}

TEST(Runner, CampaignRunIsItsReplay) {
  const auto t = scenario::ScenarioTemplate::FromFile(
      kSource + "/scenarios/slv_insertion_mc.yaml",
      testing_support::FastUnderSanitizers(
          {"simulation.step_s=0.005", "control.period_s=0.005", "simulation.integrator=heun"}));
  const output::RunRecord campaign_run = FlyCampaignRun(t, 1234, 3, "");
  const Flight replay = Fly(t.Sample(RunSeed(1234, 3)), nullptr);
  ASSERT_EQ(campaign_run.outcome, output::RunOutcome::kCompleted) << campaign_run.reason;
  EXPECT_EQ(campaign_run.seed, replay.record.seed);
  ASSERT_TRUE(campaign_run.insertion && replay.record.insertion);
  EXPECT_EQ(campaign_run.insertion->radius_error_m, replay.record.insertion->radius_error_m);
  EXPECT_EQ(campaign_run.insertion->speed_error_mps, replay.record.insertion->speed_error_mps);
  EXPECT_EQ(campaign_run.insertion->time_s, replay.record.insertion->time_s);
}

TEST(Runner, MemorySinkHoldsEveryRecordedSample) {
  Source source;
  source.file = kSource + "/scenarios/nesc/atmos_01_dropped_sphere.yaml";
  const Loaded l = Load(source);
  ASSERT_EQ(l.vehicles.size(), 1u);
  const scenario::LoadedScenario run = l.vehicles[0].scenario.Sample(std::nullopt);
  const double period_s = run.scenario.run.record_period.Seconds();
  MemoryRecorder memory;
  const Flight f = Fly(run, &memory);
  ASSERT_FALSE(memory.samples().empty());
  EXPECT_EQ(memory.samples().front().time_s, 0.0);
  EXPECT_EQ(memory.samples().back().time_s, f.sim->time().Seconds());
  // One sample per record period, and the final state.
  const auto expected = static_cast<std::size_t>(f.sim->time().Seconds() / period_s + 1e-9) + 1;
  EXPECT_GE(memory.samples().size(), expected);
  EXPECT_LE(memory.samples().size(), expected + 1);
}

}  // namespace
}  // namespace rocket6::runner
