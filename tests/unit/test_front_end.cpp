// Front-end glue written once (issue 27): the stepping rule (--step is simulation.step_s, and
// control.period_s follows it), the one step loop (runner::Advance), the exit-status map, the
// campaign options of every front end, and the one row appender of runs.csv and sweep.csv.
// References: the rules as documented in runner/runner.hpp, output/run_record.hpp and
// config/row_file.hpp; every comparison of flights is exact (bit for bit).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/row_file.hpp"
#include "core/error.hpp"
#include "mc/commands.hpp"
#include "output/run_record.hpp"
#include "runner/commands.hpp"
#include "runner/runner.hpp"
#include "sanitized.hpp"
#include "scratch_dir.hpp"

namespace rocket6 {
namespace {

const std::string kSource = ROCKET6_SOURCE_DIR;
const std::string kSphere = kSource + "/scenarios/nesc/atmos_06_sphere_drag.yaml";
const std::string kIdeal = kSource + "/scenarios/slv_insertion_ideal.yaml";

runner::Loaded LoadWith(const std::string& file, const std::vector<std::string>& overrides) {
  return runner::Load(runner::SourceOf(file, overrides, false, "original", kSource + "/data"));
}

TEST(StepRule, StepIsOneKey) {
  EXPECT_EQ(runner::WithStep({"a.b=1"}, 0.005, std::nullopt),
            (std::vector<std::string>{"simulation.step_s=0.005", "a.b=1"}));
  EXPECT_EQ(runner::WithStep({}, 0.005, "heun"),
            (std::vector<std::string>{"simulation.step_s=0.005", "simulation.integrator=heun"}));
  EXPECT_EQ(runner::WithStep({"x=1"}, std::nullopt, std::nullopt),
            (std::vector<std::string>{"x=1"}));
}

TEST(StepRule, ControlPeriodFollowsTheStep) {
  const auto run = [](const std::vector<std::string>& sets) {
    return LoadWith(kIdeal, testing_support::KickGivenUnderSanitizers(sets))
        .vehicles[0]
        .scenario.nominal()
        .scenario;
  };
  EXPECT_EQ(run({}).control.period.us, 1000);
  const sim::Scenario fast = run(runner::WithStep({}, 0.005, std::nullopt));
  EXPECT_EQ(fast.run.step.us, 5000);
  EXPECT_EQ(fast.control.period.us, 5000);
  // A period the scenario states stays its own.
  EXPECT_EQ(run({"simulation.step_s=0.002", "control.period_s=0.004"}).control.period.us, 4000);
}

TEST(StepRule, TheFastSettingFliesAsTheTwoKeysDid) {
  const auto fly = [](const std::vector<std::string>& sets) {
    runner::MemoryRecorder memory;
    runner::Fly(LoadWith(kIdeal, testing_support::KickGivenUnderSanitizers(sets))
                    .vehicles[0]
                    .scenario.Sample(std::nullopt),
                &memory);
    return memory.samples().back();
  };
  const sim::Observation one = fly(runner::WithStep({}, 0.005, "heun"));
  const sim::Observation two =
      fly({"simulation.step_s=0.005", "control.period_s=0.005", "simulation.integrator=heun"});
  EXPECT_EQ(one.time_s, two.time_s);
  EXPECT_EQ(one.alt_m, two.alt_m);
  EXPECT_EQ(one.dvbi_mps, two.dvbi_mps);
}

TEST(Advance, StepsByCountAndTimeAndFliesAsFly) {
  const runner::Loaded l = LoadWith(kSphere, {"simulation.end_time_s=3"});
  const scenario::LoadedScenario run = l.vehicles[0].scenario.Sample(std::nullopt);
  sim::VehicleSim sim(run.scenario, nullptr);
  EXPECT_FALSE(runner::Advance(sim, runner::StepLimit::Steps(10)));
  EXPECT_EQ(sim.time().us, 10 * run.scenario.run.step.us);
  EXPECT_FALSE(runner::Advance(sim, runner::StepLimit::Until(core::SimTime::FromSeconds(1.0))));
  EXPECT_EQ(sim.time().us, 1000000);
  EXPECT_TRUE(runner::Advance(sim));
  const runner::Flight f = runner::Fly(run, nullptr);
  EXPECT_EQ(sim.time().us, f.sim->time().us);
  EXPECT_EQ(sim.Observe().alt_m, f.sim->Observe().alt_m);
  EXPECT_EQ(sim.Observe().dvbi_mps, f.sim->Observe().dvbi_mps);
}

TEST(Advance, ACancelledFlightThrowsInterrupted) {
  const runner::Loaded l = LoadWith(kSphere, {"simulation.end_time_s=10"});
  const scenario::LoadedScenario run = l.vehicles[0].scenario.Sample(std::nullopt);
  sim::VehicleSim sim(run.scenario, nullptr);
  const std::atomic<bool> cancel{true};
  EXPECT_THROW(runner::Advance(sim, {}, &cancel), runner::Interrupted);
  EXPECT_EQ(sim.time().us, 1000 * run.scenario.run.step.us);  // looked at after 1000 steps
}

TEST(ExitStatus, OneMapForEveryFrontEnd) {
  using output::RunOutcome;
  EXPECT_EQ(output::ExitStatusOfRuns({}), 0);
  EXPECT_EQ(output::ExitStatusOfRuns({RunOutcome::kCompleted, RunOutcome::kEnvelopeExceeded}), 5);
  EXPECT_EQ(
      output::ExitStatusOfRuns({RunOutcome::kEnvelopeExceeded, RunOutcome::kTargetNotReached}), 5);
  // failed (3) wins over the higher 4 and 5.
  EXPECT_EQ(output::ExitStatusOfRuns({RunOutcome::kEnvelopeExceeded, RunOutcome::kFailed,
                                      RunOutcome::kTargetNotReached}),
            3);
  EXPECT_EQ(output::ExitStatusOfCampaign(0), 0);
  EXPECT_EQ(output::ExitStatusOfCampaign(2), 6);
  EXPECT_EQ(output::ExitStatusOfError(core::InputError({"f", 1, 2, "k"}, "bad")), 2);
  EXPECT_EQ(output::ExitStatusOfError(core::OutputError("disk full")), 2);
  EXPECT_EQ(output::ExitStatusOfError(std::runtime_error("other")), 1);
}

TEST(CampaignOptions, BuiltOnceFromTheRequest) {
  const runner::Loaded l = LoadWith(kSphere, {"simulation.end_time_s=1"});
  mc::CampaignRequest r;
  r.scenario = kSphere;
  r.overrides = {"simulation.end_time_s=1"};
  r.runs = 8;
  r.threads = 3;
  r.traces = 2;
  r.shard = "1/2";
  const mc::CampaignOptions c = mc::CampaignOptionsOf(r, l);
  EXPECT_EQ(c.spec.scenario, &l.vehicles[0].scenario);
  EXPECT_EQ(c.spec.master_seed, l.master_seed);  // the scenario's simulation.seed
  EXPECT_EQ(c.spec.overrides, r.overrides);
  EXPECT_EQ(c.spec.physics, "");  // a YAML scenario's
  ASSERT_TRUE(c.spec.shard.has_value());
  EXPECT_EQ(c.out_dir, "out/atmos_06_sphere_drag_mc");
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.trace_runs, 2);
  EXPECT_TRUE(c.show_progress);
  EXPECT_EQ(c.inputs, l.inputs);
  r.seed = 99;
  r.out_dir = "elsewhere";
  r.quiet = true;
  const mc::CampaignOptions d = mc::CampaignOptionsOf(r, l);
  EXPECT_EQ(d.spec.master_seed, 99u);
  EXPECT_EQ(d.out_dir, "elsewhere");
  EXPECT_FALSE(d.show_progress);
}

std::string ReadText(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RowAppender, AppendsLines) {
  const testing_support::ScratchDir dir;
  const std::string file = (dir / "runs.csv").string();
  {
    config::RowAppender rows(file);
    rows.Append("a,b");
    rows.Append("1,2");
  }
  config::RowAppender again(file);
  again.Append("3,4");
  EXPECT_EQ(ReadText(file), "a,b\n1,2\n3,4\n");
}

// The message every front end prints (exit status 2): the file and the system's reason.
std::string WriteError(const std::string& file) {
  try {
    config::RowAppender rows(file);
    rows.Append("a,b");
  } catch (const core::OutputError& e) {
    EXPECT_EQ(output::ExitStatusOfError(e), 2);
    return e.what();
  }
  return "no error";
}

TEST(RowAppender, AWriteErrorNamesTheFileAndTheCause) {
  EXPECT_EQ(WriteError("/dev/full"), "error writing /dev/full: No space left on device");
  const testing_support::ScratchDir dir;
  const std::string missing = (dir / "no_such_dir" / "sweep.csv").string();
  EXPECT_EQ(WriteError(missing), "cannot write " + missing + ": No such file or directory");
}

}  // namespace
}  // namespace rocket6
