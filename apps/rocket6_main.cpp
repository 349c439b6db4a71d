// rocket6 command line: the application's edge, where errors become messages and exit codes.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <malloc.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cadac/deck_convert.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "mc/campaign.hpp"
#include "mc/replay.hpp"
#include "output/export.hpp"
#include "output/plot.hpp"
#include "runner/report.hpp"
#include "runner/runner.hpp"
#include "sweep/sweep.hpp"

namespace {

constexpr int kExitInputError = 2;
constexpr int kExitRunFailed = 3;
// run's target_not_reached (4) and envelope_exceeded (5): output::ExitStatusOf.
constexpr int kExitSomeRunsNotCompleted = 6;  ///< mc: a run's status was not completed

using rocket6::runner::OneLine;

using rocket6::runner::WholeNumber;

struct RunOptions {
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  std::optional<int64_t> mc_run;     ///< replay this run of a campaign
  std::optional<uint64_t> seed;      ///< the campaign's master seed
  bool lenient = false;              ///< a CADAC deck's unknown variables are warnings
  std::string physics = "original";  ///< a CADAC deck's: the original's or rocket6's
  bool overwrite = false;            ///< write beside the user's files in --out
  rocket6::output::InterruptCleanup* interrupt = nullptr;
  std::string program = "rocket6";  ///< argv[0], for the command that resumes a deck's campaign
};

struct McOptions {
  std::string scenario;
  int64_t runs = 0;
  std::optional<uint64_t> seed;
  int threads = 0;
  std::string out_dir;
  bool resume = false;
  std::vector<std::string> sets;
  int64_t traces = 5;
  bool quiet = false;
  std::string physics = "original";  ///< a CADAC deck's: the original's or rocket6's
  rocket6::output::InterruptCleanup* interrupt = nullptr;
  std::string shard;                ///< "I/N": only shard I of N (mc::ShardRuns)
  std::string program = "rocket6";  ///< argv[0], for the command that resumes
};

// The clean-up of an interrupted run or campaign (output::InterruptCleanup), and the thread
// that waits for SIGINT, SIGTERM and SIGHUP: they are blocked in every thread (the mask is
// set before any is started), so that this one takes them, removes what is unfinished, says
// so and exits with 128 + the signal's number.
void HandleInterrupts(rocket6::output::InterruptCleanup* cleanup) {
  sigset_t set;
  sigemptyset(&set);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, cleanup] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    const std::vector<std::string> lines = cleanup->CleanUp();
    std::string text = fmt::format("rocket6: interrupted by {}", sig == SIGINT    ? "SIGINT"
                                                                 : sig == SIGTERM ? "SIGTERM"
                                                                                  : "SIGHUP");
    for (const auto& l : lines) text += "; " + l;
    fmt::print(stderr, "{}\n", OneLine(text));
    std::fflush(stderr);
    std::_Exit(128 + sig);
  }).detach();
}

rocket6::runner::Source SourceOf(const std::string& file, const std::vector<std::string>& sets,
                                 bool lenient, const std::string& physics = "original") {
  rocket6::runner::Source s;
  s.file = file;
  s.overrides = sets;
  s.lenient = lenient;
  s.rocket6_physics = physics == "rocket6";
  s.data_dir = ROCKET6_DATA_DIR;
  s.on_warning = [](const std::string& w) { fmt::print(stderr, "rocket6: {}\n", w); };
  return s;
}

// out/<file name without extension><suffix>, unless --out names the directory.
std::string OutDir(const std::string& out, const std::string& file, const char* suffix) {
  if (!out.empty()) return out;
  return (std::filesystem::path("out") / (std::filesystem::path(file).stem().string() + suffix))
      .string();
}

// mc, and a deck's MONTE N > 1: the campaign, then its insertion errors in one screen.
int Campaign(const McOptions& opt, const rocket6::runner::Loaded& loaded) {
  if (loaded.vehicles.size() != 1) {
    throw rocket6::core::InputError(
        {loaded.file, 0, 0, "MONTE"},
        "a Monte Carlo campaign of a deck with several vehicles: import it ('rocket6 "
        "import-cadac') and run 'rocket6 mc' on each vehicle's scenario");
  }
  rocket6::mc::CampaignOptions c;
  c.spec.scenario = &loaded.vehicles[0].scenario;
  c.spec.scenario_file = opt.scenario;
  c.spec.overrides = opt.sets;
  c.spec.runs = opt.runs;
  c.spec.master_seed = opt.seed.value_or(loaded.master_seed);
  c.out_dir = OutDir(opt.out_dir, opt.scenario, "_mc");
  c.threads = opt.threads;
  c.resume = opt.resume;
  c.trace_runs = opt.traces;
  c.show_progress = !opt.quiet;
  c.inputs = loaded.inputs;
  c.interrupt = opt.interrupt;
  c.spec.translation = loaded.vehicles[0].translation;
  if (loaded.is_deck) c.spec.physics = opt.physics;
  c.program = opt.program;
  if (!opt.shard.empty()) c.spec.shard = rocket6::mc::ParseShard(opt.shard, opt.runs);
  const rocket6::mc::CampaignResult r = rocket6::mc::RunCampaign(c);
  if (!opt.quiet) rocket6::mc::PrintCampaignSummary(stdout, c.spec, r, c.out_dir);
  // Plots drawn earlier (of an interrupted campaign, or before --resume) are redrawn.
  if (std::filesystem::exists(std::filesystem::path(c.out_dir) / "insertion_errors.png")) {
    std::fflush(stdout);
    const char* env = std::getenv("ROCKET6_PLOT_SCRIPT");
    rocket6::output::PlotWith(opt.quiet ? std::vector<std::string>{c.out_dir, "--quiet"}
                                        : std::vector<std::string>{c.out_dir},
                              env != nullptr ? env : ROCKET6_PLOT_SCRIPT);
  }
  const auto not_completed = r.statistics["failed"].get<int64_t>();
  if (not_completed > 0) {
    fmt::print(stderr, "rocket6 mc: {} of {} runs did not complete (statistics.json by_status)\n",
               not_completed, r.runs);
    return kExitSomeRunsNotCompleted;
  }
  return 0;
}

int MonteCarlo(const McOptions& opt) {
  return Campaign(opt, rocket6::runner::Load(SourceOf(opt.scenario, opt.sets, false, opt.physics)));
}

// run: every vehicle of the scenario or deck sampled (validated) before the first flies; several
// fly one after the other, each into its own directory. A deck asking for MONTE N > 1 is a
// campaign, unless one of its runs is replayed.
int Run(const RunOptions& opt) {
  const std::string out_dir = OutDir(opt.out_dir, opt.scenario, "");
  const rocket6::runner::Loaded loaded =
      rocket6::runner::Load(SourceOf(opt.scenario, opt.sets, opt.lenient, opt.physics));
  const bool replay = opt.mc_run || opt.seed;
  if (loaded.is_deck && loaded.monte_runs > 1 && !replay) {
    McOptions mc;
    mc.scenario = opt.scenario;
    mc.out_dir = OutDir(opt.out_dir, opt.scenario, "_mc");
    mc.runs = loaded.monte_runs;
    mc.sets = opt.sets;
    mc.quiet = opt.quiet;
    mc.physics = opt.physics;
    mc.interrupt = opt.interrupt;
    mc.program = opt.program;
    return Campaign(mc, loaded);
  }
  if (replay) {
    fmt::print(stderr,
               "rocket6: warning: {} flies the campaign's run only if the campaign flew this "
               "scenario, unchanged, with the same --set, --step and --integrator options, "
               "which cannot be checked here: 'rocket6 replay CAMPAIGN_DIR K' flies run K "
               "with the campaign's own settings and checks it against its runs.csv\n",
               opt.mc_run ? fmt::format("--mc-run {}", *opt.mc_run) : std::string("--seed"));
  }
  // Without --mc-run and --seed, the dispersed values take their means.
  const std::optional<uint64_t> run_seed =
      rocket6::runner::ReplaySeed(loaded, opt.mc_run, opt.seed);
  std::vector<rocket6::scenario::LoadedScenario> runs;
  for (const auto& v : loaded.vehicles) runs.push_back(v.scenario.Sample(run_seed));
  // Every output directory is checked before the first vehicle flies.
  std::vector<rocket6::runner::RunDirectory> dirs(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    rocket6::runner::RunDirectory& out = dirs[k];
    out.dir = rocket6::runner::VehicleDirectory(loaded, k, out_dir);
    out.translation = loaded.vehicles[k].translation;
    out.mc_run = opt.mc_run;
    out.master_seed = opt.seed;
    out.inputs = loaded.inputs;
    out.overwrite = opt.overwrite;
    out.interrupt = opt.interrupt;
    out.show_progress = !opt.quiet;
    rocket6::runner::CheckRunDirectory(out);
  }
  int status = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const rocket6::runner::RunDirectory& out = dirs[k];
    const rocket6::runner::Flight f = rocket6::runner::FlyToDirectory(std::move(runs[k]), out);
    if (!opt.quiet) rocket6::runner::PrintRunSummary(stdout, f, out.dir);
    for (const auto& w : f.sim->warnings()) fmt::print(stderr, "rocket6: warning: {}\n", w);
    // One line for an outcome other than completed. With several vehicles the exit status is
    // failed (3) if any failed, else the highest of the others (4 target_not_reached,
    // 5 envelope_exceeded).
    const rocket6::output::RunOutcome o = f.record.outcome;
    if (f.sim->status() == rocket6::sim::RunStatus::kFailed) {
      fmt::print(stderr, "rocket6: run failed: {}\n", f.sim->failure_reason());
    } else if (o != rocket6::output::RunOutcome::kCompleted) {
      fmt::print(stderr, "rocket6: {}: {}\n", rocket6::output::OutcomeName(o), f.record.reason);
    }
    const int code = rocket6::output::ExitStatusOf(o);
    if (status != kExitRunFailed && code > status) status = code;
    if (code == kExitRunFailed) status = kExitRunFailed;
  }
  return status;
}

struct SweepCliOptions {
  std::string scenario;
  std::vector<std::string> vary, sets;
  int64_t runs = 0;
  std::optional<uint64_t> seed;
  int threads = 0;
  std::string out_dir;
  bool resume = false;
  bool quiet = false;
};

// sweep: the grid of --vary values into sweep.csv (sweep/sweep.hpp), then its plots.
int Sweep(const SweepCliOptions& opt) {
  rocket6::sweep::SweepOptions o;
  o.spec.source = SourceOf(opt.scenario, opt.sets, false);
  for (const auto& v : opt.vary) o.spec.axes.push_back(rocket6::sweep::ParseAxis(v));
  o.spec.runs = opt.runs;
  o.spec.master_seed = opt.seed;
  o.out_dir = OutDir(opt.out_dir, opt.scenario, "_sweep");
  o.threads = opt.threads;
  o.resume = opt.resume;
  o.show_progress = !opt.quiet;
  const rocket6::sweep::SweepResult r = rocket6::sweep::RunSweep(o);
  if (!opt.quiet) {
    fmt::print("rocket6 sweep: {} points of {}, {} flown now on {} threads in {:.1f} s: {}\n",
               r.points, opt.scenario, r.ran, r.threads, r.wall_time_s, r.table);
  }
  std::fflush(stdout);  // before the plot script's lines
  const char* env = std::getenv("ROCKET6_SWEEP_PLOT_SCRIPT");
  return rocket6::output::Plot(o.out_dir, env != nullptr ? env : ROCKET6_SWEEP_PLOT_SCRIPT);
}

struct ImportOptions {
  std::string deck;
  std::string out;
  bool lenient = false;
  std::string physics = "original";
};

// import-cadac: a CADAC input deck to rocket6 scenario files, checked by loading them.
int ImportCadac(const ImportOptions& opt) {
  rocket6::config::CheckNotAnInput(opt.out, {opt.deck});  // before the deck is even read
  const rocket6::runner::Loaded loaded =
      rocket6::runner::Load(SourceOf(opt.deck, {}, opt.lenient, opt.physics));
  if (!loaded.is_deck) {
    throw rocket6::core::InputError({opt.deck, 0, 0, ""},
                                    "not a CADAC input deck (expected a .asc file or one whose "
                                    "first word is TITLE)");
  }
  const std::vector<std::string> files = rocket6::runner::WriteTranslations(loaded, opt.out);
  for (std::size_t k = 0; k < files.size(); ++k) {
    fmt::print("rocket6: wrote {} (vehicle {} of {})\n", files[k], k + 1, opt.deck);
  }
  if (loaded.monte_runs > 1) {
    fmt::print("rocket6: the deck asks for MONTE {} {}: rocket6 mc SCENARIO --runs {}\n",
               loaded.monte_runs, loaded.master_seed, loaded.monte_runs);
  }
  return 0;
}

struct ConvertOptions {
  std::string deck;
  std::string out;
};

// convert-aero-deck, convert-weather-deck: a CADAC table deck to a rocket6 table file.
int ConvertDeck(rocket6::cadac::DeckKind kind, const ConvertOptions& opt) {
  const std::size_t n = rocket6::cadac::ConvertDeckFile(kind, opt.deck, opt.out);
  fmt::print("rocket6: wrote {} ({} tables from {})\n", opt.out, n, opt.deck);
  return 0;
}

struct PlotOptions {
  std::vector<std::string> dirs;
  std::string columns;  ///< "a,b,c": these columns of each run, overlaid
  std::string out;      ///< the --columns figure (default FIRST_DIR/columns.png)
  bool overwrite = false;
};

// plot: tools/rocket6_plot.py, or the script ROCKET6_PLOT_SCRIPT names.
int Plot(const PlotOptions& opt) {
  const char* env = std::getenv("ROCKET6_PLOT_SCRIPT");
  const std::string script = env != nullptr ? env : ROCKET6_PLOT_SCRIPT;
  if (opt.columns.empty()) {
    if (opt.dirs.size() != 1 || !opt.out.empty()) {
      throw rocket6::core::InputError({"plot", 0, 0, ""},
                                      "several directories and --out go with --columns");
    }
    return rocket6::output::Plot(opt.dirs[0], script);
  }
  std::vector<std::string> args = opt.dirs;
  args.insert(args.end(), {"--columns", opt.columns});
  if (!opt.out.empty()) {
    // The figure goes where it was asked for, never over a file it did not draw.
    if (std::filesystem::exists(opt.out) && !opt.overwrite) {
      throw rocket6::core::InputError(
          {opt.out, 0, 0, ""}, "exists: refusing to replace it (another --out, or --overwrite)");
    }
    args.insert(args.end(), {"--out", opt.out});
  }
  return rocket6::output::PlotWith(args, script);
}

struct ReplayCliOptions {
  std::string campaign_dir;
  std::string run_text;
  std::string out_dir;
  bool overwrite = false;
  bool quiet = false;
};

// replay: run K of a campaign with the campaign's own settings, checked against runs.csv.
int Replay(const ReplayCliOptions& opt, rocket6::output::InterruptCleanup* interrupt) {
  rocket6::mc::ReplayOptions o;
  o.campaign_dir = opt.campaign_dir;
  o.run = static_cast<int64_t>(
      WholeNumber("replay K", opt.run_text, rocket6::runner::kMaxCampaignRuns - 1));
  o.out_dir = opt.out_dir;
  o.overwrite = opt.overwrite;
  o.base = SourceOf("", {}, false);
  o.interrupt = interrupt;
  const rocket6::mc::ReplayResult r = rocket6::mc::ReplayCampaignRun(o);
  if (!opt.quiet) rocket6::runner::PrintRunSummary(stdout, r.flight, r.out_dir);
  std::fflush(stdout);
  if (!r.campaign_row) {
    fmt::print(stderr,
               "rocket6 replay: run {} is not in {}/runs.csv yet (an interrupted campaign): "
               "nothing to compare\n",
               o.run, opt.campaign_dir);
  } else if (!r.differing.empty()) {
    fmt::print(stderr, "rocket6 replay: run {} differs from its row in {}/runs.csv in {}\n", o.run,
               opt.campaign_dir, fmt::join(r.differing, ", "));
    return 1;
  } else {
    fmt::print("rocket6 replay: run {} of {} matches its runs.csv row bit for bit\n", o.run,
               opt.campaign_dir);
  }
  return rocket6::output::ExitStatusOf(r.flight.record.outcome);
}

int Export(const rocket6::output::ExportOptions& o) {
  for (const auto& f : rocket6::output::ExportRun(o)) fmt::print("rocket6: wrote {}\n", f);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rocket6: six-degree-of-freedom simulation of a three-stage solid booster's ascent to "
      "orbit.\nExit status: 0 success, 2 bad input (one message naming file:line:column and key), "
      "3 run failed (non-finite state), 4 target not reached (no cut-off), 5 envelope exceeded, "
      "6 (mc) some runs did not complete, 1 other error."};
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run one trajectory; write trajectory.csv, summary.json and scenario_effective.yaml.");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML; see docs/scenarios.md)")
      ->required();
  run_cmd->add_option("--out,-o", run.out_dir,
                      "Output directory (default out/<scenario name>): new, or an earlier "
                      "result of rocket6 run, replaced whole only after the run has finished; "
                      "anything else is refused (see --overwrite)");
  run_cmd->add_option("--set,-s", run.sets,
                      "Override a scenario value, e.g. --set simulation.step_s=0.002 "
                      "(repeatable; value parsed as YAML, validated like the file)");
  std::optional<double> run_step, mc_step;
  std::optional<std::string> run_integrator, mc_integrator;
  constexpr const char* kStepHelp =
      "Integration step and control period, both S seconds, as the original's int_step: the "
      "same as --set simulation.step_s=S --set control.period_s=S. 0.005 keeps the insertion "
      "within the guidance goal at about a quarter of the time of the scenarios' 0.001 (a "
      "fifth with --integrator heun; docs/performance.md)";
  run_cmd->add_option("--step", run_step, kStepHelp)->check(CLI::Range(1e-6, 1.0));
  constexpr const char* kIntegratorHelp =
      "The plant's integration method: rk4 (classical Runge-Kutta, the default) or heun "
      "(second order, half the evaluations); the same as --set simulation.integrator=M. "
      "--step 0.005 --integrator heun is the fast setting of docs/performance.md";
  run_cmd->add_option("--integrator", run_integrator, kIntegratorHelp)
      ->check(CLI::IsMember({"rk4", "heun"}));
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");
  run_cmd->add_flag("--overwrite", run.overwrite,
                    "Write into an --out that holds other files (the scenario's own directory, "
                    "notes): rocket6's files are moved in, the others kept; a file of the same "
                    "name as an output that rocket6 did not write, or an input, is still "
                    "refused");
  // Seeds and run indices are read as text and checked here (WholeNumber): CLI11 wraps a
  // negative number or one beyond 64 bits silently.
  std::optional<std::string> run_mc_run_text, run_seed_text, mc_seed_text;
  run_cmd->add_option("--mc-run", run_mc_run_text,
                      "Replay run K of a Monte Carlo campaign ('rocket6 mc'): the same draws and "
                      "noise, with full outputs. Without --mc-run and --seed, dispersed values "
                      "take their means");
  run_cmd->add_option("--seed", run_seed_text,
                      "Master seed of the campaign to replay (default: simulation.seed); alone, "
                      "replays its run 0");
  run_cmd->add_flag("--lenient", run.lenient,
                    "For a CADAC input deck (.asc or first word TITLE, see docs/cadac_decks.md): "
                    "unknown deck variables are warnings, not errors");
  const auto physics_option = [](CLI::App* cmd, std::string& physics) {
    cmd->add_option("--physics", physics,
                    "For a CADAC input deck: 'original' flies it as the original does (its own "
                    "values, the compatibility profile rocket6g); 'rocket6' flies rocket6's own "
                    "physics with the native scenarios' replacements (docs/cadac_decks.md)")
        ->check(CLI::IsMember({"original", "rocket6"}));
  };
  physics_option(run_cmd, run.physics);

  ImportOptions import;
  CLI::App* import_cmd = app.add_subcommand(
      "import-cadac",
      "Translate an original CADAC ROCKET6 input deck (input_insertion.asc) into a rocket6 "
      "scenario (docs/cadac_decks.md); a deck with several vehicles gives OUT_1.yaml, ...");
  import_cmd->add_option("deck", import.deck, "CADAC input deck (.asc)")->required();
  import_cmd->add_option("--out,-o", import.out, "Scenario file to write (YAML)")->required();
  import_cmd->add_flag("--lenient", import.lenient,
                       "Unknown deck variables are warnings, not errors");
  physics_option(import_cmd, import.physics);

  McOptions mc;
  CLI::App* mc_cmd = app.add_subcommand(
      "mc",
      "Monte Carlo campaign: fly the scenario --runs times with its dispersions drawn anew for "
      "each run; write runs.csv, statistics.json, campaign.json and traces/ into --out.");
  mc_cmd->add_option("scenario", mc.scenario, "Scenario file (YAML; see docs/scenarios.md)")
      ->required();
  mc_cmd->add_option("--runs,-n", mc.runs, "Number of runs")
      ->required()
      ->check(CLI::Range(int64_t{1}, rocket6::runner::kMaxCampaignRuns));
  mc_cmd->add_option("--seed", mc_seed_text,
                     "Master seed; run k flies with seed MixSeed(seed, k) (default: "
                     "simulation.seed)");
  mc_cmd->add_option("--threads,-j", mc.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  mc_cmd->add_option("--out,-o", mc.out_dir, "Campaign directory (default out/<scenario name>_mc)");
  mc_cmd->add_flag("--resume", mc.resume,
                   "Continue the campaign in --out: fly only the runs missing from its runs.csv");
  mc_cmd->add_option("--set,-s", mc.sets,
                     "Override a scenario value, as for run (repeatable; a value may be a "
                     "distribution, e.g. --set 'wind.speed_scale={gauss: {mean: 1, sigma: 0.2}}')");
  mc_cmd
      ->add_option("--traces", mc.traces,
                   "Keep the trajectories of the first N runs in traces/ (default 5)")
      ->check(CLI::Range(0, 100000));
  physics_option(mc_cmd, mc.physics);
  mc_cmd->add_option("--step", mc_step, kStepHelp)->check(CLI::Range(1e-6, 1.0));
  mc_cmd->add_option("--integrator", mc_integrator, kIntegratorHelp)
      ->check(CLI::IsMember({"rk4", "heun"}));
  mc_cmd->add_flag("--quiet,-q", mc.quiet, "No progress and no summary");
  mc_cmd->add_option("--shard", mc.shard,
                     "Fly only shard I of N (I/N, 0 <= I < N): runs floor(I R/N) .. floor((I+1) "
                     "R/N) - 1 of the R runs, into a directory of its own; rocket6 mc-merge "
                     "joins the shards (docs/cluster.md)");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge_cmd = app.add_subcommand(
      "mc-merge",
      "Merge the shard directories of one campaign ('rocket6 mc --shard I/N') into --out: the "
      "runs.csv and statistics.json one process would have written.");
  merge_cmd->add_option("shard_dirs", merge_dirs, "The shards' directories, each once")->required();
  merge_cmd->add_option("--out,-o", merge_out, "Directory of the merged campaign")->required();

  ConvertOptions aero, weather;
  CLI::App* aero_cmd = app.add_subcommand(
      "convert-aero-deck",
      "Convert the SLV's CADAC aero deck (aero_deck_SLV.asc) to a rocket6 table file (YAML with "
      "units; see data/slv/README.md).");
  aero_cmd->add_option("deck", aero.deck, "CADAC aero deck (.asc)")->required();
  aero_cmd->add_option("--out,-o", aero.out, "Table file to write (YAML), replaced atomically")
      ->required();
  CLI::App* weather_cmd = app.add_subcommand(
      "convert-weather-deck",
      "Convert a CADAC weather deck (weather_deck_Wallops.asc) to a rocket6 table file (YAML "
      "with units; see data/slv/README.md).");
  weather_cmd->add_option("deck", weather.deck, "CADAC weather deck (.asc)")->required();
  weather_cmd
      ->add_option("--out,-o", weather.out, "Table file to write (YAML), replaced atomically")
      ->required();

  SweepCliOptions sweep;
  std::optional<double> sweep_step;
  std::optional<std::string> sweep_integrator;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep",
      "Trade study: fly the scenario at every point of the full factorial grid of the --vary "
      "values (dispersed values at their means, or a --runs campaign per point); write "
      "sweep.csv (a row per point), sweep.json and sweep_<key>.png into --out.");
  sweep_cmd->add_option("scenario", sweep.scenario, "Scenario file (YAML)")->required();
  sweep_cmd
      ->add_option("--vary", sweep.vary,
                   "A key and its values: KEY=START:STOP:COUNT (evenly spaced, both ends "
                   "included) or KEY=V1,V2,... (repeatable: the grid of all)")
      ->required();
  sweep_cmd->add_option("--runs,-n", sweep.runs, "A Monte Carlo campaign of N runs per point")
      ->check(CLI::Range(int64_t{1}, rocket6::runner::kMaxCampaignRuns));
  std::optional<std::string> sweep_seed_text;  // checked by WholeNumber, as mc's
  sweep_cmd->add_option("--seed", sweep_seed_text, "The campaigns' master seed (with --runs)");
  sweep_cmd->add_option("--threads,-j", sweep.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd->add_option("--out,-o", sweep.out_dir, "Sweep directory (default out/<name>_sweep)");
  sweep_cmd->add_flag("--resume", sweep.resume, "Continue the sweep in --out");
  sweep_cmd->add_option("--set,-s", sweep.sets, "Override a scenario value, as for run");
  sweep_cmd->add_option("--step", sweep_step, kStepHelp)->check(CLI::Range(1e-6, 1.0));
  sweep_cmd->add_option("--integrator", sweep_integrator, kIntegratorHelp)
      ->check(CLI::IsMember({"rk4", "heun"}));
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "No progress and no summary");

  PlotOptions plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw the trajectory traces of a run directory into RUN_DIR/trajectory.png; of a "
      "campaign directory ('rocket6 mc'), the insertion scatter with its 50 % error ellipse and "
      "the flight path angle histogram into DIR/insertion_errors.png and the first runs' traces "
      "into DIR/traces.png; with --columns, those columns of one or more runs, overlaid "
      "(matplotlib, via /usr/bin/python3; docs/visualisation.md).");
  plot_cmd
      ->add_option("run_dir", plot.dirs,
                   "Output directory of 'rocket6 run' or 'rocket6 mc' "
                   "(several with --columns)")
      ->required();
  plot_cmd->add_option("--columns,-c", plot.columns,
                       "Comma-separated trajectory.csv columns, one panel each against time_s, "
                       "every RUN_DIR overlaid (written to FIRST_RUN_DIR/columns.png)");
  plot_cmd->add_option("--out,-o", plot.out, "The --columns figure's file (PNG)");
  plot_cmd->add_flag("--overwrite", plot.overwrite, "Replace an existing --out file");

  ReplayCliOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay",
      "Fly run K of a Monte Carlo campaign again, alone, with the campaign's own scenario and "
      "settings (campaign.json: overrides, --step, --integrator, physics, master seed), write "
      "its full outputs as 'rocket6 run' does, and check its result against the campaign's "
      "runs.csv row (exit 1 if it differs).");
  replay_cmd->add_option("campaign_dir", replay.campaign_dir, "Directory of 'rocket6 mc'")
      ->required();
  replay_cmd->add_option("run", replay.run_text, "The run's index K")->required();
  replay_cmd->add_option("--out,-o", replay.out_dir,
                         "Output directory (default out/<campaign directory name>_run<K>), as "
                         "for run");
  replay_cmd->add_flag("--overwrite", replay.overwrite, "As for run");
  replay_cmd->add_flag("--quiet,-q", replay.quiet, "Print only the comparison");

  rocket6::output::ExportOptions exp;
  CLI::App* export_cmd = app.add_subcommand(
      "export",
      "Export a run's trajectory for visualisation: --kml writes RUN_DIR/trajectory.kml (Google "
      "Earth: the path extruded to the ground, a placemark per event), --czml writes "
      "RUN_DIR/trajectory.czml (Cesium: position and attitude over time); docs/visualisation.md.");
  export_cmd->add_option("run_dir", exp.run_dir, "Output directory of 'rocket6 run'")->required();
  export_cmd->add_flag("--kml", exp.kml, "Write trajectory.kml");
  export_cmd->add_flag("--czml", exp.czml, "Write trajectory.czml");
  export_cmd->add_flag("--overwrite", exp.overwrite,
                       "Write into a run directory that also holds the user's files (a file of "
                       "an export's name rocket6 did not write is still refused)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line naming the option, like every other input error (CLI11's own print adds a
    // second line).
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return kExitInputError;
  }
  // --step and --integrator come first, so that an explicit --set of their keys has the last
  // word.
  const auto with_step = [](std::vector<std::string>& sets, const std::optional<double>& step,
                            const std::optional<std::string>& integrator) {
    if (integrator) sets.insert(sets.begin(), "simulation.integrator=" + *integrator);
    if (!step) return;
    const std::string s = fmt::format("{}", *step);
    sets.insert(sets.begin(), {"simulation.step_s=" + s, "control.period_s=" + s});
  };
  with_step(run.sets, run_step, run_integrator);
  with_step(mc.sets, mc_step, mc_integrator);
  sweep.sets = rocket6::runner::WithStep(sweep.sets, sweep_step, sweep_integrator);

  // Lives until the process exits: the interrupt thread may use it at any time.
  rocket6::output::InterruptCleanup interrupts;
  try {
    constexpr uint64_t kMaxSeed = std::numeric_limits<uint64_t>::max();
    if (run_seed_text) run.seed = WholeNumber("--seed", *run_seed_text, kMaxSeed);
    if (mc_seed_text) mc.seed = WholeNumber("--seed", *mc_seed_text, kMaxSeed);
    if (sweep_seed_text) sweep.seed = WholeNumber("--seed", *sweep_seed_text, kMaxSeed);
    // A run of a campaign of at most --runs' largest count; runner::ReplaySeed checks a
    // deck's own MONTE count.
    if (run_mc_run_text) {
      run.mc_run = static_cast<int64_t>(
          WholeNumber("--mc-run", *run_mc_run_text, rocket6::runner::kMaxCampaignRuns - 1));
    }
    if (*run_cmd || *mc_cmd || *replay_cmd) HandleInterrupts(&interrupts);
    run.program = mc.program = argv[0];
    run.interrupt = &interrupts;
    mc.interrupt = &interrupts;
    if (*run_cmd) {
      // One malloc arena for the run's few threads (YAML parsing, the trajectory writer): a
      // thread's own arena starts on fresh pages, and here a fresh page costs about 10 us
      // (64 fewer page faults a run). A campaign keeps an arena per thread.
      mallopt(M_ARENA_MAX, 1);
      const int status = Run(run);
      // Everything is written and closed: leave without freeing what the run loaded (YAML
      // trees, table caches) piece by piece, which the system takes back at once anyway
      // (about 1.5 ms of a 50 ms run).
      std::fflush(nullptr);
      std::_Exit(status);
    }
    if (*mc_cmd) return MonteCarlo(mc);
    if (*merge_cmd) {
      const auto m = rocket6::mc::MergeShards(merge_dirs, merge_out);
      fmt::print("rocket6 mc-merge: {} runs from {} shards into {}\n", m.runs, m.shards, merge_out);
      return m.statistics["failed"].get<int64_t>() > 0 ? kExitSomeRunsNotCompleted : 0;
    }
    if (*sweep_cmd) return Sweep(sweep);
    if (*import_cmd) return ImportCadac(import);
    if (*aero_cmd) return ConvertDeck(rocket6::cadac::DeckKind::kSlvAero, aero);
    if (*weather_cmd) return ConvertDeck(rocket6::cadac::DeckKind::kWallopsWeather, weather);
    if (*plot_cmd) return Plot(plot);
    if (*replay_cmd) return Replay(replay, &interrupts);
    if (*export_cmd) return Export(exp);
  } catch (const rocket6::core::InputError& e) {
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return kExitInputError;
  } catch (const rocket6::core::OutputError& e) {
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return kExitInputError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return 1;
  }
  return 0;
}
