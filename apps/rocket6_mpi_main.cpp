// rocket6-mpi: `rocket6 mc` on MPI ranks (mpirun -n K rocket6-mpi mc SCENARIO --runs N ...).
// A program of its own rather than an option of rocket6: rocket6 is linked statically, and
// an MPI library is linked dynamically (its transports are plug-ins that it loads at start).
// The options are those of `rocket6 mc`; --threads is per rank (default 1: one rank a core
// is mpirun's usual layout). Argument parsing only; the campaign is mc::RunMpiCampaign.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "mc/campaign.hpp"
#include "mc/mpi_campaign.hpp"
#include "runner/runner.hpp"

namespace {

constexpr int kExitInputError = 2;
constexpr int kExitSomeRunsNotCompleted = 6;

using rocket6::runner::OneLine;

using rocket6::runner::WholeNumber;

}  // namespace

int main(int argc, char** argv) {
  rocket6::mc::MpiWorld world(&argc, &argv);
  const bool rank0 = world.rank() == 0;

  CLI::App app{
      "rocket6-mpi: rocket6's Monte Carlo campaigns on MPI ranks (mpirun -n K rocket6-mpi mc "
      "...). runs.csv and statistics.json are the bytes 'rocket6 mc' writes, for any number of "
      "ranks and threads. Exit status as rocket6's (docs/cluster.md)."};
  app.require_subcommand(1);
  struct {
    std::string scenario, out_dir, shard;
    int64_t runs = 0;
    std::optional<std::string> seed;  ///< checked by WholeNumber
    std::string physics = "original";
    int threads = 1;
    bool resume = false, quiet = false;
    std::vector<std::string> sets;
    int64_t traces = 5;
    std::optional<double> step;
    std::optional<std::string> integrator;
  } mc;
  CLI::App* mc_cmd = app.add_subcommand(
      "mc",
      "Monte Carlo campaign on the job's ranks: as 'rocket6 mc' (see rocket6 mc --help); "
      "rank 0 writes the campaign directory");
  mc_cmd->add_option("scenario", mc.scenario, "Scenario file (YAML; see docs/scenarios.md)")
      ->required();
  mc_cmd->add_option("--runs,-n", mc.runs, "Number of runs")
      ->required()
      ->check(CLI::Range(int64_t{1}, rocket6::runner::kMaxCampaignRuns));
  mc_cmd->add_option("--seed", mc.seed, "Master seed (default: simulation.seed)");
  mc_cmd->add_option("--threads,-j", mc.threads, "Worker threads of each rank (default 1)")
      ->check(CLI::Range(1, 1024));
  mc_cmd->add_option("--out,-o", mc.out_dir, "Campaign directory (default out/<scenario name>_mc)");
  mc_cmd->add_flag("--resume", mc.resume, "Continue the campaign in --out");
  mc_cmd->add_option("--set,-s", mc.sets, "Override a scenario value, as for rocket6 mc");
  mc_cmd->add_option("--traces", mc.traces, "Keep the trajectories of the first N runs")
      ->check(CLI::Range(0, 100000));
  mc_cmd->add_option("--step", mc.step, "Integration step and control period (s)")
      ->check(CLI::Range(1e-6, 1.0));
  mc_cmd->add_option("--integrator", mc.integrator, "rk4 or heun")
      ->check(CLI::IsMember({"rk4", "heun"}));
  mc_cmd->add_option("--shard", mc.shard,
                     "Fly only shard I of N (I/N): runs floor(I R/N) .. floor((I+1) R/N) - 1; "
                     "merge the shards with rocket6 mc-merge");
  mc_cmd->add_option("--physics", mc.physics, "For a CADAC input deck: 'original' or 'rocket6'")
      ->check(CLI::IsMember({"original", "rocket6"}));
  mc_cmd->add_flag("--quiet,-q", mc.quiet, "No progress and no summary");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // The same arguments on every rank: rank 0 alone speaks.
    if (e.get_exit_code() == 0) return rank0 ? app.exit(e) : 0;
    if (rank0) fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return kExitInputError;
  }
  if (mc.integrator) mc.sets.insert(mc.sets.begin(), "simulation.integrator=" + *mc.integrator);
  if (mc.step) {
    const std::string s = fmt::format("{}", *mc.step);
    mc.sets.insert(mc.sets.begin(), {"simulation.step_s=" + s, "control.period_s=" + s});
  }

  // Every rank loads the scenario; a failure on any is printed once, by the lowest failing rank.
  std::optional<rocket6::runner::Loaded> loaded;
  rocket6::mc::CampaignOptions c;
  const auto failure = world.Agree([&] {
    rocket6::runner::Source s;
    s.file = mc.scenario;
    s.overrides = mc.sets;
    s.rocket6_physics = mc.physics == "rocket6";
    s.data_dir = ROCKET6_DATA_DIR;
    if (rank0) s.on_warning = [](const std::string& w) { fmt::print(stderr, "rocket6: {}\n", w); };
    loaded.emplace(rocket6::runner::Load(s));
    if (loaded->vehicles.size() != 1) {
      throw rocket6::core::InputError(
          {loaded->file, 0, 0, "MONTE"},
          "a Monte Carlo campaign of a deck with several vehicles: import it ('rocket6 "
          "import-cadac') and run a campaign of each vehicle's scenario");
    }
    c.spec.scenario = &loaded->vehicles[0].scenario;
    c.spec.scenario_file = mc.scenario;
    c.spec.overrides = mc.sets;
    c.spec.runs = mc.runs;
    c.spec.master_seed = mc.seed
                             ? WholeNumber("--seed", *mc.seed, std::numeric_limits<uint64_t>::max())
                             : loaded->master_seed;
    c.inputs = loaded->inputs;
    c.spec.translation = loaded->vehicles[0].translation;
    if (!mc.shard.empty()) c.spec.shard = rocket6::mc::ParseShard(mc.shard, mc.runs);
  });
  const auto report = [](const rocket6::mc::RankFailure& f) {
    if (f.print_here) fmt::print(stderr, "rocket6: error: {}\n", OneLine(f.message));
    return f.exit_code;
  };
  if (failure) return report(*failure);

  c.out_dir = mc.out_dir.empty() ? (std::filesystem::path("out") /
                                    (std::filesystem::path(mc.scenario).stem().string() + "_mc"))
                                       .string()
                                 : mc.out_dir;
  c.threads = mc.threads;
  c.resume = mc.resume;
  c.trace_runs = mc.traces;
  c.show_progress = !mc.quiet;
  const auto outcome = rocket6::mc::RunMpiCampaign(world, c, [](const auto& r) {
    return r.statistics["failed"].template get<int64_t>() > 0 ? kExitSomeRunsNotCompleted : 0;
  });
  if (outcome.failure) return report(*outcome.failure);
  if (outcome.result) {
    const auto& r = *outcome.result;
    if (!mc.quiet) rocket6::mc::PrintCampaignSummary(stdout, c.spec, r, c.out_dir);
    const auto not_completed = r.statistics["failed"].get<int64_t>();
    if (not_completed > 0) {
      fmt::print(stderr, "rocket6 mc: {} of {} runs did not complete (statistics.json by_status)\n",
                 not_completed, r.runs);
    }
  }
  return outcome.status;
}
