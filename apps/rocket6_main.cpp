// rocket6 command line: argument parsing only. Each command is a function of the layers below
// (runner/commands.hpp, mc/commands.hpp, sweep, output, cadac); an error becomes one line and
// an exit status at this edge (runner::ReportError).
#include <fmt/format.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <limits>

#include "cadac/deck_convert.hpp"
#include "mc/replay.hpp"
#include "options.hpp"
#include "output/export.hpp"
#include "output/plot.hpp"
#include "sweep/sweep.hpp"
#include "trade/payload_search.hpp"

namespace r6 = rocket6;

int main(int argc, char** argv) {
  CLI::App app{
      "rocket6: six-degree-of-freedom simulation of a three-stage solid booster's ascent to "
      "orbit.\nExit status: 0 success, 2 bad input (one message naming file:line:column and key), "
      "3 run failed (non-finite state), 4 target not reached (no cut-off), 5 envelope exceeded, "
      "6 (mc) some runs did not complete, 1 other error."};
  app.set_version_flag("--version", "rocket6 " ROCKET6_VERSION);
  app.require_subcommand(1);
  const char* set_help = "Override a scenario value: KEY=VALUE (YAML, validated as the file)";
  r6::runner::RunRequest run;
  std::vector<std::string> run_sets, sweep_sets, merge_dirs;
  bool lenient = false, replay_quiet = false, import_overwrite = false, deck_overwrite = false;
  std::string physics = "original", import_deck, import_out, replay_run, sweep_scenario;
  std::string merge_out, deck, deck_out;
  r6::apps::StepOptions run_step, sweep_step;
  std::optional<std::string> run_mc_run, run_seed, sweep_seed;  // for WholeNumber
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run one trajectory; write trajectory.csv, summary.json and scenario_effective.yaml.");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML; docs/scenarios.md)")
      ->required();
  run_cmd->add_option("--out,-o", run.out_dir, "Output directory (out/<name>), replaced whole");
  run_cmd->add_option("--set,-s", run_sets, set_help);
  run_step.Add(run_cmd);
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");
  run_cmd->add_flag("--overwrite", run.overwrite, "Write into an --out that holds other files");
  run_cmd->add_option("--mc-run", run_mc_run, "Replay run K of a campaign (else: the means)");
  run_cmd->add_option("--seed", run_seed, "Master seed of the campaign to replay");
  run_cmd->add_flag("--lenient", lenient, "A CADAC deck's unknown variables are warnings");
  r6::apps::AddPhysics(run_cmd, physics);

  CLI::App* import_cmd = app.add_subcommand(
      "import-cadac", "A CADAC input deck to a rocket6 scenario (OUT_1.yaml, ... for several)");
  import_cmd->add_option("deck", import_deck, "CADAC input deck (.asc)")->required();
  import_cmd->add_option("--out,-o", import_out, "Scenario file to write (YAML)")->required();
  import_cmd->add_flag("--lenient", lenient, "Unknown deck variables are warnings, not errors");
  import_cmd->add_flag("--overwrite", import_overwrite, "Replace an existing --out file");
  r6::apps::AddPhysics(import_cmd, physics);

  r6::apps::McOptions mc;
  CLI::App* mc_cmd = mc.Add(app, "Monte Carlo campaign: --runs runs, each with its own draws",
                            "Worker threads (default: all cores)");
  CLI::App* merge_cmd = app.add_subcommand("mc-merge", "Merge a campaign's shard directories");
  merge_cmd->add_option("shard_dirs", merge_dirs, "The shards' directories, each once")->required();
  merge_cmd->add_option("--out,-o", merge_out, "Directory of the merged campaign")->required();
  CLI::App* aero_cmd =
      app.add_subcommand("convert-aero-deck",
                         "The SLV's CADAC aero deck to a rocket6 table file (data/slv/README.md)");
  CLI::App* weather_cmd = app.add_subcommand(
      "convert-weather-deck", "A CADAC weather deck to a rocket6 table file (data/slv/README.md)");
  for (CLI::App* cmd : {aero_cmd, weather_cmd}) {
    cmd->add_option("deck", deck, "CADAC deck (.asc)")->required();
    cmd->add_option("--out,-o", deck_out, "Table file to write (YAML)")->required();
    cmd->add_flag("--overwrite", deck_overwrite, "Replace an existing --out file");
  }

  r6::sweep::SweepRequest sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep",
      "Trade study: the scenario flown at every point of the grid of --vary values (or "
      "a --runs campaign per point): sweep.csv, sweep.json, sweep_<key>.png");
  sweep_cmd->add_option("scenario", sweep_scenario, "Scenario (YAML), or with --resume a sweep");
  sweep_cmd->add_option("--vary", sweep.vary, "KEY=START:STOP:COUNT or KEY=V1,V2,... (repeatable)");
  sweep_cmd->add_option("--runs,-n", sweep.runs, "A Monte Carlo campaign of N runs per point")
      ->check(CLI::Range(int64_t{1}, r6::runner::kMaxCampaignRuns));
  sweep_cmd->add_option("--seed", sweep_seed, "The campaigns' master seed (with --runs)");
  sweep_cmd->add_flag("--max-payload", sweep.max_payload,
                      "A capability map: each point's heaviest payload (as 'rocket6 payload')");
  sweep_cmd->add_option("--reserve", sweep.payload.reserve_kg, "With --max-payload: as payload's");
  sweep_cmd->add_option("--precision", sweep.payload.precision_kg, "With --max-payload: likewise");
  sweep_cmd->add_option("--threads,-j", sweep.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd->add_option("--out,-o", sweep.out_dir, "Sweep directory (default out/<name>_sweep)");
  sweep_cmd->add_flag("--resume", sweep.resume, "Continue the sweep (sweep --resume DIR)");
  sweep_cmd->add_option("--set,-s", sweep_sets, set_help);
  sweep_step.Add(sweep_cmd);
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "No progress and no summary");

  r6::output::PlotRequest plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw a run's or a campaign's figures into its directory, or with --columns those "
      "columns of several runs (docs/visualisation.md)");
  plot_cmd->add_option("run_dir", plot.dirs, "Directory of 'rocket6 run' or 'mc'")->required();
  plot_cmd->add_option("--columns,-c", plot.columns, "trajectory.csv columns, comma-separated");
  plot_cmd->add_option("--out,-o", plot.out, "The --columns figure (FIRST_RUN_DIR/columns.png)");
  plot_cmd->add_flag("--overwrite", plot.overwrite,
                     "Replace an existing figure rocket6 did not draw (--out, unmarked folders)");

  r6::trade::PayloadRequest payload;
  std::string payload_scenario;
  std::vector<std::string> payload_sets;
  r6::apps::StepOptions payload_step;
  CLI::App* payload_cmd = app.add_subcommand(
      "payload",
      "The heaviest payload that reaches the scenario's target inside the envelope, with its "
      "designed ascent (bracketing and bisection): payload_search.csv, payload.json");
  payload_cmd->add_option("scenario", payload_scenario, "Scenario file (YAML)")->required();
  payload_cmd->add_option("--reserve", payload.spec.reserve_kg,
                          "Fuel a feasible trial keeps at cut-off, kg (default 0)");
  payload_cmd->add_option("--precision", payload.spec.precision_kg,
                          "Width of the final bracket, kg (default 1)");
  payload_cmd->add_option("--max", payload.spec.max_kg,
                          "Largest payload tried, kg (default 100000)");
  payload_cmd->add_option("--out,-o", payload.out_dir, "Directory (default out/<name>_payload)");
  payload_cmd->add_flag("--resume", payload.resume, "Continue the search in --out");
  payload_cmd->add_option("--set,-s", payload_sets, set_help);
  payload_step.Add(payload_cmd);
  payload_cmd->add_flag("--quiet,-q", payload.quiet, "No progress and no summary");

  r6::mc::ReplayOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay",
      "Fly run K of a campaign again with its own settings, as 'rocket6 run' does, "
      "and check it against its runs.csv row (exit 1 if it differs)");
  replay_cmd->add_option("campaign_dir", replay.campaign_dir, "Directory of 'mc'")->required();
  replay_cmd->add_option("run", replay_run, "The run's index K")->required();
  replay_cmd->add_option("--out,-o", replay.out_dir, "Output directory (out/<campaign>_run<K>)");
  replay_cmd->add_flag("--overwrite", replay.overwrite, "As for run");
  replay_cmd->add_flag("--quiet,-q", replay_quiet, "Print only the comparison");

  r6::output::ExportOptions exp;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Export a run's trajectory: RUN_DIR/trajectory.kml, trajectory.czml");
  export_cmd->add_option("run_dir", exp.run_dir, "Output directory of 'rocket6 run'")->required();
  export_cmd->add_flag("--kml", exp.kml, "Write trajectory.kml (Google Earth; neither: both)");
  export_cmd->add_flag("--czml", exp.czml, "Write trajectory.czml (Cesium)");
  export_cmd->add_flag("--overwrite", exp.overwrite, "Write beside the user's files");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line naming the option or the command nearest a mistyped one (CLI11 gives two).
    return r6::runner::ReportUsageError(e.what(), argc > 1 ? argv[1] : "",
                                        r6::apps::CommandNames(app));
  }
  r6::runner::IgnoreFileSizeSignal();
  r6::output::InterruptCleanup interrupts;  // the signal thread may use it at any time
  const auto source = [](const std::string& file, const std::vector<std::string>& sets,
                         bool lenient, const std::string& physics) {
    return r6::runner::SourceOf(file, sets, lenient, physics, ROCKET6_DATA_DIR);
  };
  plot.script = r6::output::PlotScript("ROCKET6_PLOT_SCRIPT", ROCKET6_PLOT_SCRIPT);
  sweep.plot_script =
      r6::output::PlotScript("ROCKET6_SWEEP_PLOT_SCRIPT", ROCKET6_SWEEP_PLOT_SCRIPT);
  run.program = mc.request.program = argv[0];
  run.interrupt = mc.request.interrupt = replay.interrupt = &interrupts;
  try {
    using r6::runner::WholeNumber;
    constexpr uint64_t kMaxSeed = std::numeric_limits<uint64_t>::max();
    if (*run_cmd || *mc_cmd || *replay_cmd || *sweep_cmd || *payload_cmd) {
      r6::runner::HandleInterrupts(&interrupts);
    }
    if (*run_cmd) {
      if (run_seed) run.seed = WholeNumber("--seed", *run_seed, kMaxSeed);
      const uint64_t max_run = r6::runner::kMaxCampaignRuns - 1;  // a deck's: ReplaySeed
      if (run_mc_run)
        run.mc_run = static_cast<int64_t>(WholeNumber("--mc-run", *run_mc_run, max_run));
      mallopt(M_ARENA_MAX, 1);  // a thread's own arena starts on fresh pages: 10 us each
      const int status = r6::mc::RunCommand(
          run, source(run.scenario, run_step.Apply(run_sets), lenient, physics), plot.script);
      std::fflush(nullptr);  // all written: leave without freeing the loaded trees (1.5 ms)
      std::_Exit(status);
    }
    if (*mc_cmd) {
      mc.Resolve();  // the seed, the step, and mc --resume DIR from its campaign.json
      r6::mc::CampaignRequest& m = mc.request;
      const auto loaded = r6::runner::Load(source(m.scenario, m.overrides, false, m.physics));
      return r6::mc::CampaignCommand(m, loaded, plot.script);
    }
    if (*merge_cmd) return r6::mc::MergeCommand(merge_dirs, merge_out);
    if (*sweep_cmd) {
      if (sweep_seed) sweep.seed = WholeNumber("--seed", *sweep_seed, kMaxSeed);
      sweep.source = source(sweep_scenario, sweep_step.Apply(sweep_sets), false, "original");
      return r6::sweep::SweepCommand(sweep);
    }
    if (*payload_cmd) {
      payload.spec.source =
          source(payload_scenario, payload_step.Apply(payload_sets), false, "original");
      return r6::trade::PayloadCommand(payload);
    }
    if (*import_cmd) {
      return r6::runner::ImportCadac(source(import_deck, {}, lenient, physics), import_out,
                                     import_overwrite);
    }
    using r6::cadac::DeckKind;
    if (*aero_cmd)
      return r6::runner::ConvertDeck(DeckKind::kSlvAero, deck, deck_out, deck_overwrite);
    if (*weather_cmd)
      return r6::runner::ConvertDeck(DeckKind::kWallopsWeather, deck, deck_out, deck_overwrite);
    if (*plot_cmd) return r6::output::PlotCommand(plot);
    if (*replay_cmd) {
      replay.base = source("", {}, false, "original");
      return r6::mc::ReplayCommand(replay, replay_run, replay_quiet);
    }
    if (*export_cmd) return r6::output::ExportCommand(exp);
  } catch (const std::exception& e) {
    return r6::runner::ReportError(e);
  }
  return 0;
}
