// Options shared by rocket6 and rocket6-mpi: --step and --integrator, --physics and all of mc's
// and sweep's (rocket6-mpi mc and sweep take exactly those of rocket6's). Parsing only.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mc/commands.hpp"
#include "runner/runner.hpp"
#include "sweep/sweep.hpp"

namespace rocket6::apps {

/// --step and --integrator, which runner::WithStep turns into overrides.
struct StepOptions {
  std::optional<double> step;
  std::optional<std::string> integrator;
  void Add(CLI::App* cmd) {
    cmd->add_option("--step", step,
                    "Integration step S s (int_step; the control period follows): --set "
                    "simulation.step_s=S; 0.005 with heun is docs/performance.md's fast setting")
        ->check(CLI::Range(1e-6, 1.0));
    cmd->add_option("--integrator", integrator,
                    "rk4 (the default), heun (second order, half the evaluations) or ab2 "
                    "(two-step, second order, one evaluation): --set simulation.integrator=M")
        ->check(CLI::IsMember({"rk4", "heun", "ab2"}));
  }
  std::vector<std::string> Apply(const std::vector<std::string>& sets) const {
    return runner::WithStep(sets, step, integrator);
  }
};

inline void AddPhysics(CLI::App* cmd, std::string& physics) {
  cmd->add_option("--physics", physics,
                  "For a CADAC deck: 'original' (its own values, profile rocket6g) or 'rocket6' "
                  "(rocket6's physics; docs/cadac_decks.md)")
      ->check(CLI::IsMember({"original", "rocket6"}));
}

/// mc's options. A seed is text for runner::WholeNumber: CLI11 wraps a negative number or one
/// beyond 64 bits silently.
struct McOptions {
  mc::CampaignRequest request;
  std::optional<std::string> seed;
  StepOptions step;
  CLI::App* Add(CLI::App& app, const char* about, const char* threads_help) {
    cmd = app.add_subcommand("mc", about);
    cmd->add_option("scenario", request.scenario, "Scenario (YAML), or with --resume a campaign");
    cmd->add_option("--runs,-n", request.runs, "Number of runs")
        ->check(CLI::Range(int64_t{1}, runner::kMaxCampaignRuns));
    cmd->add_option("--seed", seed, "Master seed: run k's is MixSeed(seed, k) (simulation.seed)");
    cmd->add_option("--threads,-j", request.threads, threads_help)->check(CLI::Range(1, 1024));
    cmd->add_option("--out,-o", request.out_dir, "Campaign directory (out/<name>_mc)");
    cmd->add_flag("--resume", request.resume, "Fly the runs missing (mc --resume DIR)");
    cmd->add_option(
        "--set,-s", request.overrides,
        "As for run; a value may be a distribution: 'KEY={gauss: {mean: 1, sigma: 1}}'");
    cmd->add_option("--traces", request.traces, "Keep the first N runs' trajectories (5)")
        ->check(CLI::Range(0, 100000));
    AddPhysics(cmd, request.physics);
    step.Add(cmd);
    cmd->add_flag("--quiet,-q", request.quiet, "No progress and no summary");
    // rocket6-mpi takes it too, for the same command lines, and draws none anyway.
    cmd->add_flag("!--no-plots", request.plots, "Draw no figures at the end");
    cmd->add_option("--shard", request.shard,
                    "Fly only shard I/N: runs floor(I R/N) .. floor((I+1) R/N) - 1 into a "
                    "directory of its own, for rocket6 mc-merge (docs/cluster.md)");
    return cmd;
  }

  /// After parsing: the seed, the step, mc::CompleteRequest (mc --resume DIR's campaign.json).
  void Resolve() {
    if (seed) request.seed = runner::WholeNumber("--seed", *seed, UINT64_MAX);
    request.overrides = step.Apply(request.overrides);  // once: Resolve is called once
    request = mc::CompleteRequest(request, cmd->count("--traces"), cmd->count("--physics"));
    if (request.seed) seed = std::to_string(*request.seed);
  }
  CLI::App* cmd = nullptr;
};

/// sweep's options; the seed is text, as mc's.
struct SweepOptions {
  sweep::SweepRequest request;
  std::string scenario;
  std::vector<std::string> sets;
  std::optional<std::string> seed;
  StepOptions step;
  CLI::App* Add(CLI::App& app, const char* threads_help) {
    sweep::SweepRequest& r = request;
    cmd = app.add_subcommand("sweep",
                             "Trade study: the scenario at every point of a grid of "
                             "--vary values: sweep.csv, sweep.json, sweep_<key>.png");
    cmd->add_option("scenario", scenario, "Scenario (YAML), or with --resume a sweep");
    cmd->add_option("--vary", r.vary, "KEY=START:STOP:COUNT or KEY=V1,V2,...");
    cmd->add_option("--runs,-n", r.runs, "A Monte Carlo campaign of N runs per point")
        ->check(CLI::Range(int64_t{1}, runner::kMaxCampaignRuns));
    cmd->add_option("--seed", seed, "The campaigns' master seed (with --runs)");
    cmd->add_flag("--max-payload", r.max_payload, "Capability map: each point's heaviest payload");
    cmd->add_option("--reserve", r.payload.reserve_kg, "With --max-payload: as payload's");
    cmd->add_option("--precision", r.payload.precision_kg, "With --max-payload: likewise");
    cmd->add_option("--threads,-j", r.threads, threads_help)->check(CLI::Range(1, 1024));
    cmd->add_option("--out,-o", r.out_dir, "Sweep directory (default out/<name>_sweep)");
    cmd->add_flag("--resume", r.resume, "Continue the sweep (sweep --resume DIR)");
    cmd->add_option("--set,-s", sets, "As for run: KEY=VALUE");
    step.Add(cmd);
    cmd->add_flag("--quiet,-q", r.quiet, "No progress and no summary");
    cmd->add_option("--shard", r.shard, "Only points I, I+N, ... for mc-merge (docs/cluster.md)");
    return cmd;
  }
  const sweep::SweepRequest& Resolve() {  // after parsing: the seed, the step, the source
    if (seed) request.seed = runner::WholeNumber("--seed", *seed, UINT64_MAX);
    request.source =
        runner::SourceOf(scenario, step.Apply(sets), false, "original", ROCKET6_DATA_DIR);
    return request;
  }
  CLI::App* cmd = nullptr;
};

}  // namespace rocket6::apps
