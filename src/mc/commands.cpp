#include "mc/commands.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "mc/replay.hpp"
#include "mc/shard.hpp"
#include "output/plot.hpp"
#include "output/run_record.hpp"
#include "runner/report.hpp"

namespace rocket6::mc {

namespace {

// The campaign directory of a resume from a directory, or empty.
std::string ResumeDirectory(const CampaignRequest& request) {
  if (!request.resume) return {};
  if (request.scenario.empty()) return request.out_dir;
  std::error_code ec;
  if (!std::filesystem::is_directory(request.scenario, ec)) return {};
  if (!request.out_dir.empty() &&
      !std::filesystem::equivalent(request.scenario, request.out_dir, ec)) {
    throw core::InputError({request.scenario, 0, 0, ""},
                           fmt::format("is a campaign's directory and --out names another ({}): "
                                       "give it once, 'mc --resume DIR'",
                                       request.out_dir));
  }
  return request.scenario;
}

CampaignRequest ResumeRequest(const std::string& dir, CampaignRequest given, bool traces_given,
                              bool physics_given) {
  const std::string file = (std::filesystem::path(dir) / "campaign.json").string();
  const CampaignFile c = ReadCampaignFile(
      file, fmt::format("rocket6 mc --resume {} takes the campaign's scenario and options from it "
                        "(or give them all: the scenario, --runs, --seed, --out)",
                        dir));
  // An option given beside --resume DIR that is not the campaign's: one line naming both.
  const auto agree = [&](bool given_here, const std::string& drop, const std::string& asked,
                         const std::string& recorded) {
    if (given_here && asked != recorded) {
      throw core::InputError(
          {file, 0, 0, ""},
          fmt::format("the campaign was flown with {}, not {}: --resume continues it as it was "
                      "(drop {}, or start another campaign in another --out)",
                      recorded, asked, drop));
    }
  };
  CampaignRequest r = std::move(given);
  agree(r.runs != 0, "--runs", fmt::format("--runs {}", r.runs), fmt::format("--runs {}", c.runs));
  agree(r.seed.has_value(), "--seed", fmt::format("--seed {}", r.seed.value_or(0)),
        fmt::format("--seed {}", c.master_seed));
  const auto sets = [](const std::vector<std::string>& overrides) {
    std::vector<std::string> s;
    for (const auto& o : overrides) s.push_back("--set " + output::ShellQuote(o));
    return s.empty() ? std::string("no --set") : fmt::format("{}", fmt::join(s, " "));
  };
  agree(!r.overrides.empty(), "--set, --step and --integrator (kept as --set)", sets(r.overrides),
        sets(c.overrides));
  const std::string physics = c.physics.empty() ? "original" : c.physics;
  agree(physics_given, "--physics", "--physics " + r.physics, "--physics " + physics);
  const nlohmann::json& traces = c.json.value("trace_runs", nlohmann::json());
  if (!traces.is_number_integer() || traces.get<int64_t>() < 0 || traces.get<int64_t>() > 100000) {
    throw core::InputError({file, 0, 0, "trace_runs"},
                           fmt::format("is {}, expected a whole number from 0 to 100000",
                                       traces.is_null() ? "missing" : traces.dump()));
  }
  agree(traces_given, "--traces", fmt::format("--traces {}", r.traces),
        fmt::format("--traces {}", traces.get<int64_t>()));
  const std::string shard =
      c.shard ? fmt::format("{}/{}", c.shard->index, c.shard->count) : std::string();
  agree(!r.shard.empty(), "--shard", "--shard " + r.shard,
        shard.empty() ? std::string("no --shard") : "--shard " + shard);
  r.scenario = ScenarioOfCampaign(c.json, file);
  r.runs = c.runs;
  r.seed = c.master_seed;
  r.overrides = c.overrides;
  r.physics = physics;
  r.traces = traces.get<int64_t>();
  r.shard = shard;
  r.out_dir = dir;
  r.resume = true;
  return r;
}

}  // namespace

CampaignRequest CompleteRequest(CampaignRequest request, bool traces_given, bool physics_given) {
  const std::string dir = ResumeDirectory(request);
  if (!dir.empty()) return ResumeRequest(dir, std::move(request), traces_given, physics_given);
  if (request.scenario.empty()) {
    throw core::InputError({"mc", 0, 0, ""},
                           "a scenario is required (or --resume DIR, a campaign's directory)");
  }
  if (request.runs == 0) throw core::InputError({"mc", 0, 0, ""}, "--runs is required");
  // Before the scenario is loaded and its ascent designed (half a second): a campaign in the
  // way is refused at once.
  if (!request.resume) {
    RefuseCampaignWithoutResume(runner::DefaultOutDir(request.out_dir, request.scenario, "_mc"));
  }
  return request;
}

CampaignOptions CampaignOptionsOf(const CampaignRequest& request, const runner::Loaded& loaded) {
  if (loaded.vehicles.size() != 1) {
    throw core::InputError({loaded.file, 0, 0, "MONTE"},
                           "a Monte Carlo campaign of a deck with several vehicles: import it "
                           "('rocket6 import-cadac') and run 'rocket6 mc' on each vehicle's "
                           "scenario");
  }
  CampaignOptions c;
  c.spec.scenario = &loaded.vehicles[0].scenario;
  c.spec.scenario_file = request.scenario;
  c.spec.overrides = request.overrides;
  c.spec.runs = request.runs;
  c.spec.master_seed = request.seed.value_or(loaded.master_seed);
  c.spec.translation = loaded.vehicles[0].translation;
  if (loaded.is_deck) c.spec.physics = request.physics;
  if (!request.shard.empty()) c.spec.shard = ParseShard(request.shard, request.runs);
  c.out_dir = runner::DefaultOutDir(request.out_dir, request.scenario, "_mc");
  c.threads = request.threads;
  c.resume = request.resume;
  c.trace_runs = request.traces;
  c.show_progress = !request.quiet;
  c.inputs = loaded.inputs;
  c.interrupt = request.interrupt;
  c.program = request.program;
  return c;
}

int CampaignStatus(const CampaignResult& r) {
  const auto not_completed = r.statistics["failed"].get<int64_t>();
  if (not_completed > 0) {
    fmt::print(stderr, "rocket6 mc: {} of {} runs did not complete (statistics.json by_status)\n",
               not_completed, r.runs);
  }
  return output::ExitStatusOfCampaign(not_completed);
}

int CampaignCommand(const CampaignRequest& request, const runner::Loaded& loaded,
                    const std::string& plot_script) {
  const CampaignOptions c = CampaignOptionsOf(request, loaded);
  const CampaignResult r = RunCampaign(c);
  if (!request.quiet) PrintCampaignSummary(stdout, c.spec, r, c.out_dir);
  // The figures, from the whole runs.csv (those drawn earlier, of an interrupted campaign or
  // before --resume, were removed by RunCampaign as stale). Only a note when they cannot be
  // drawn: the campaign's results are on disk and its status is theirs.
  if (request.plots && ::access(output::kPlotPython, X_OK) != 0) {
    fmt::print(stderr,
               "rocket6 mc: note: no figures drawn: {} not found (Debian: apt-get install "
               "python3-matplotlib; --no-plots skips them)\n",
               output::kPlotPython);
  } else if (request.plots) {
    std::fflush(stdout);
    std::vector<std::string> args = {c.out_dir, "--campaign-end"};
    if (request.quiet) args.emplace_back("--quiet");
    if (output::PlotWith(args, plot_script) != 0) {
      fmt::print(stderr,
                 "rocket6 mc: note: the campaign's figures were not drawn (rocket6 plot {} "
                 "draws them; --no-plots skips them)\n",
                 output::ShellQuote(c.out_dir));
    }
  }
  return CampaignStatus(r);
}

int RunCommand(const runner::RunRequest& request, const runner::Source& source,
               const std::string& plot_script) {
  const runner::Loaded loaded = runner::Load(source);
  if (loaded.is_deck && loaded.monte_runs > 1 && !request.mc_run && !request.seed) {
    CampaignRequest mc;
    mc.scenario = request.scenario;
    mc.overrides = source.overrides;
    mc.out_dir = runner::DefaultOutDir(request.out_dir, request.scenario, "_mc");
    mc.runs = loaded.monte_runs;
    mc.quiet = request.quiet;
    mc.physics = source.rocket6_physics ? "rocket6" : "original";
    mc.interrupt = request.interrupt;
    mc.program = request.program;
    return CampaignCommand(mc, loaded, plot_script);
  }
  return runner::FlyVehicles(request, loaded);
}

int ReplayCommand(ReplayOptions o, const std::string& run_text, bool quiet) {
  o.run =
      static_cast<int64_t>(runner::WholeNumber("replay K", run_text, runner::kMaxCampaignRuns - 1));
  const ReplayResult r = ReplayCampaignRun(o);
  if (!quiet) runner::PrintRunSummary(stdout, r.flight, r.out_dir);
  std::fflush(stdout);
  if (!r.campaign_row) {
    fmt::print(stderr,
               "rocket6 replay: run {} is not in {}/runs.csv yet (an interrupted campaign): "
               "nothing to compare\n",
               o.run, o.campaign_dir);
  } else if (!r.differing.empty()) {
    fmt::print(stderr, "rocket6 replay: run {} differs from its row in {}/runs.csv in {}\n", o.run,
               o.campaign_dir, fmt::join(r.differing, ", "));
    return output::kExitError;
  } else {
    fmt::print("rocket6 replay: run {} of {} matches its runs.csv row bit for bit\n", o.run,
               o.campaign_dir);
  }
  return output::ExitStatusOf(r.flight.record.outcome);
}

int MergeCommand(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  const MergeResult m = MergeShards(shard_dirs, out_dir);
  fmt::print("rocket6 mc-merge: {} runs from {} shards into {}\n", m.runs, m.shards, out_dir);
  return output::ExitStatusOfCampaign(m.statistics["failed"].get<int64_t>());
}

}  // namespace rocket6::mc
