// rocket6 command line: the application's edge, where errors become messages and exit codes.
#include <fmt/format.h>
#include <malloc.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cadac/cadac_deck.hpp"
#include "cadac/deck_convert.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "mc/campaign.hpp"
#include "output/run_output.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace {

constexpr int kExitInputError = 2;
constexpr int kExitRunFailed = 3;

// A message as one line: a line break or other control character from the input (a quoted
// key may hold one) is shown escaped, so that every error is exactly one line.
std::string OneLine(std::string_view message) {
  std::string out;
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7F) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out;
}

struct RunOptions {
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  std::optional<int64_t> mc_run;  ///< replay this run of a campaign
  std::optional<uint64_t> seed;   ///< the campaign's master seed
  bool lenient = false;           ///< a CADAC deck's unknown variables are warnings
};

// A CADAC input deck (docs/cadac_decks.md) translated, its warnings on stderr.
rocket6::cadac::CadacDeck ImportDeck(const std::string& file, bool lenient, bool warn = true) {
  rocket6::cadac::CadacImportOptions o;
  o.lenient = lenient;
  o.data_dir = ROCKET6_DATA_DIR;
  rocket6::cadac::CadacDeck deck = rocket6::cadac::ImportCadacDeck(file, o);
  if (warn) {
    for (const auto& w : deck.warnings) fmt::print(stderr, "rocket6: {}\n", w);
  }
  return deck;
}

// The seed of campaign run `opt.mc_run` (0 when only --seed is given) of master seed
// `opt.seed` (default: the scenario's simulation.seed), or none for a run with the means.
std::optional<uint64_t> ReplaySeed(const RunOptions& opt) {
  if (!opt.mc_run && !opt.seed) return std::nullopt;
  const uint64_t master =
      opt.seed ? *opt.seed
      : rocket6::cadac::IsCadacDeck(opt.scenario)
          ? ImportDeck(opt.scenario, opt.lenient, false).monte_seed
          : rocket6::scenario::LoadScenario(opt.scenario, opt.sets).scenario.run.seed;
  return rocket6::core::MixSeed(master, static_cast<uint64_t>(opt.mc_run.value_or(0)));
}

void PrintSummary(const rocket6::sim::Scenario& s, const rocket6::sim::VehicleSim& sim,
                  double wall_s, const std::string& dir) {
  const auto o = sim.Observe();
  fmt::print("rocket6: {} — {}\n", s.name,
             sim.status() == rocket6::sim::RunStatus::kCompleted ? "completed" : "FAILED");
  for (const auto& e : sim.events())
    fmt::print("  event {:<18} t = {:10.4f} s\n", e.name, e.time_s);
  fmt::print("  final: t {:.3f} s  alt {:.3f} m  lat {:.8f} deg  lon {:.8f} deg\n", o.time_s,
             o.alt_m, o.lat_deg, o.lon_deg);
  fmt::print("         v_NED [{:.4f}, {:.4f}, {:.4f}] m/s  |v_BI| {:.4f} m/s  mach {:.4f}\n",
             o.vn_mps, o.ve_mps, o.vd_mps, o.dvbi_mps, o.mach);
  fmt::print(
      "         euler psi/theta/phi [{:.4f}, {:.4f}, {:.4f}] deg  pqr [{:.4f}, {:.4f}, {:.4f}] "
      "deg/s\n",
      o.psi_deg, o.theta_deg, o.phi_deg, o.p_degps, o.q_degps, o.r_degps);
  if (const auto& in = sim.insertion()) {
    fmt::print("  *** Boost engine cut-off time = {:.4f} s ***\n", in->time_s);
    fmt::print(
        "  Orbital position = {:.3f} m  Inertial speed = {:.4f} m/s  Flight path angle = "
        "{:.6f} deg\n",
        in->radius_m, in->inertial_speed_mps, in->flight_path_angle_deg);
    fmt::print("  Position error = {:.4f} m  Speed error = {:.5f} m/s  Angle error = {:.6f} deg\n",
               in->radius_error_m, in->speed_error_mps, in->flight_path_angle_error_deg);
    fmt::print(
        "  Orbit: perigee {:.3f} km, apogee {:.3f} km, inclination {:.4f} deg; "
        "fuel left {:.1f} kg\n",
        in->perigee_altitude_m / 1e3, in->apogee_altitude_m / 1e3, in->inclination_deg,
        in->fuel_remaining_kg);
  } else if (s.guidance.configured) {
    fmt::print("  no boost engine cut-off: guidance did not reach its target\n");
  }
  fmt::print("  {} steps of {} s in {:.3f} s wall ({:.0f} simulated s per wall s)\n", sim.steps(),
             s.run.step.Seconds(), wall_s, wall_s > 0 ? o.time_s / wall_s : 0.0);
  fmt::print("  outputs: {}/{{trajectory.csv, summary.json, scenario_effective.yaml}}\n", dir);
}

// What summary.json says of the dispersed values and, for a replayed campaign run, which.
void AddDispersionSummary(const RunOptions& opt, const rocket6::scenario::LoadedScenario& loaded,
                          nlohmann::json& summary) {
  if (!loaded.dispersed.empty()) {
    nlohmann::json d = nlohmann::json::object();
    for (const auto& v : loaded.dispersed) d[v.key] = v.value;
    summary["dispersed"] = d;
  }
  if (opt.mc_run || opt.seed) {
    summary["monte_carlo"] = {{"run", opt.mc_run.value_or(0)},
                              {"run_seed", loaded.scenario.run.seed}};
    if (opt.seed) summary["monte_carlo"]["master_seed"] = *opt.seed;
  }
}

// Flies a loaded scenario into out_dir; `imported` (a deck's translation) is written beside.
int FlyAndWrite(const RunOptions& opt, const rocket6::scenario::LoadedScenario& loaded,
                const std::string& out_dir, const std::string& imported) {
  const auto& scenario = loaded.scenario;
  rocket6::output::OutputDirectory dir(out_dir);
  if (!imported.empty()) {
    rocket6::output::WriteTextFile(dir.File("imported_scenario.yaml"), imported);
  }
  rocket6::output::CsvTrajectoryWriter writer(dir.File("trajectory.csv"));
  // The effective scenario's text is made while the vehicle flies, on the other core (the
  // flight does not touch loaded.effective).
  std::future<std::string> effective = std::async(
      std::launch::async, [&loaded] { return rocket6::scenario::EmitYaml(loaded.effective); });
  const auto t0 = std::chrono::steady_clock::now();
  rocket6::sim::VehicleSim sim(scenario, &writer);
  sim.RunToEnd();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writer.Close();
  nlohmann::json summary = rocket6::output::MakeSummary(scenario, sim, wall_s);
  AddDispersionSummary(opt, loaded, summary);
  rocket6::output::WriteTextFile(dir.File("summary.json"), summary.dump(2) + "\n");
  rocket6::output::WriteTextFile(dir.File("scenario_effective.yaml"), effective.get());
  dir.Commit();
  if (!opt.quiet) PrintSummary(scenario, sim, wall_s, dir.final_dir());
  if (sim.status() == rocket6::sim::RunStatus::kFailed) {
    fmt::print(stderr, "rocket6: run failed: {}\n", sim.failure_reason());
    return kExitRunFailed;
  }
  return 0;
}

int MonteCarloOfDeck(const RunOptions& opt, const rocket6::cadac::CadacDeck& deck);

int Run(const RunOptions& opt) {
  const std::string out_dir =
      opt.out_dir.empty()
          ? (std::filesystem::path("out") / std::filesystem::path(opt.scenario).stem()).string()
          : opt.out_dir;
  // Everything is validated before anything is written.
  rocket6::scenario::LoadOptions load;
  load.run_seed = ReplaySeed(opt);
  if (!rocket6::cadac::IsCadacDeck(opt.scenario)) {
    return FlyAndWrite(opt, rocket6::scenario::LoadScenario(opt.scenario, opt.sets, load), out_dir,
                       "");
  }
  const rocket6::cadac::CadacDeck deck = ImportDeck(opt.scenario, opt.lenient);
  if (deck.monte_runs > 1 && !opt.mc_run && !opt.seed) return MonteCarloOfDeck(opt, deck);
  // Every vehicle is loaded before the first flies; several fly one after the other, each
  // into its own directory.
  std::vector<rocket6::scenario::LoadedScenario> loaded;
  for (std::size_t k = 0; k < deck.vehicles.size(); ++k)
    loaded.push_back(rocket6::cadac::LoadCadacScenario(deck, k, opt.sets, load));
  int status = 0;
  for (std::size_t k = 0; k < loaded.size(); ++k) {
    const std::string dir = loaded.size() == 1
                                ? out_dir
                                : (std::filesystem::path(out_dir) / deck.vehicles[k].name).string();
    status = std::max(status, FlyAndWrite(opt, loaded[k], dir, deck.vehicles[k].yaml));
  }
  return status;
}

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
};

// mc: a campaign, then its insertion errors in one screen.
int MonteCarlo(const McOptions& opt) {
  rocket6::mc::CampaignOptions c;
  c.spec.scenario_file = opt.scenario;
  c.spec.overrides = opt.sets;
  c.spec.runs = opt.runs;
  c.spec.master_seed =
      opt.seed ? *opt.seed
               : rocket6::scenario::LoadScenario(opt.scenario, opt.sets).scenario.run.seed;
  c.out_dir = opt.out_dir.empty() ? (std::filesystem::path("out") /
                                     (std::filesystem::path(opt.scenario).stem().string() + "_mc"))
                                        .string()
                                  : opt.out_dir;
  c.threads = opt.threads;
  c.resume = opt.resume;
  c.trace_runs = opt.traces;
  c.show_progress = !opt.quiet;
  const rocket6::mc::CampaignResult r = rocket6::mc::RunCampaign(c);
  if (opt.quiet) return 0;
  const auto& st = r.statistics;
  fmt::print("rocket6 mc: {} runs of {} (master seed {}), {} flown now on {} threads in {:.1f} s\n",
             r.runs, opt.scenario, c.spec.master_seed, r.ran, r.threads, r.wall_time_s);
  fmt::print("  completed {}, failed {}\n", st["completed"].get<int64_t>(),
             st["failed"].get<int64_t>());
  for (const char* name :
       {"beco_time_s", "radius_error_m", "speed_error_mps", "flight_path_angle_error_deg"}) {
    const auto& m = st["metrics"][name];
    if (m["mean"].is_null()) continue;
    fmt::print("  {:<28} mean {:>12.6g}  sigma {:>12.6g}  (n = {})\n", name,
               m["mean"].get<double>(), m["sigma"].is_null() ? 0.0 : m["sigma"].get<double>(),
               m["count"].get<int64_t>());
  }
  fmt::print("  outputs: {}/{{runs.csv, statistics.json, campaign.json, traces/}}\n", c.out_dir);
  return 0;
}

// MONTE N SEED with N > 1: the campaign 'rocket6 mc' flies, of the deck's translation
// (written into the campaign directory, which a resumed campaign finds again).
int MonteCarloOfDeck(const RunOptions& opt, const rocket6::cadac::CadacDeck& deck) {
  if (deck.vehicles.size() != 1) {
    throw rocket6::core::InputError(
        {deck.file, 0, 0, "MONTE"},
        "a Monte Carlo campaign of a deck with several vehicles: import it ('rocket6 "
        "import-cadac') and run 'rocket6 mc' on each vehicle's scenario");
  }
  rocket6::cadac::LoadCadacScenario(deck, 0, opt.sets);  // a bad translation is refused first
  McOptions mc;
  mc.out_dir = opt.out_dir.empty() ? (std::filesystem::path("out") /
                                      (std::filesystem::path(opt.scenario).stem().string() + "_mc"))
                                         .string()
                                   : opt.out_dir;
  std::filesystem::create_directories(mc.out_dir);
  mc.scenario = (std::filesystem::path(mc.out_dir) / "imported_scenario.yaml").string();
  rocket6::output::WriteTextFile(mc.scenario, deck.vehicles[0].yaml);
  mc.runs = deck.monte_runs;
  mc.seed = deck.monte_seed;
  mc.sets = opt.sets;
  mc.quiet = opt.quiet;
  return MonteCarlo(mc);
}

struct ImportOptions {
  std::string deck;
  std::string out;
  bool lenient = false;
};

// import-cadac: a CADAC input deck to rocket6 scenario files, checked by loading them.
int ImportCadac(const ImportOptions& opt) {
  const rocket6::cadac::CadacDeck deck = ImportDeck(opt.deck, opt.lenient);
  for (std::size_t k = 0; k < deck.vehicles.size(); ++k)
    rocket6::cadac::LoadCadacScenario(deck, k, {});
  const std::filesystem::path out(opt.out);
  for (std::size_t k = 0; k < deck.vehicles.size(); ++k) {
    std::filesystem::path file = out;
    if (deck.vehicles.size() > 1) {
      file = out.parent_path() /
             fmt::format("{}_{}{}", out.stem().string(), k + 1, out.extension().string());
    }
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    rocket6::output::WriteTextFile(file.string(), deck.vehicles[k].yaml);
    fmt::print("rocket6: wrote {} (vehicle {} of {})\n", file.string(), k + 1, opt.deck);
  }
  if (deck.monte_runs > 1) {
    fmt::print("rocket6: the deck asks for MONTE {} {}: rocket6 mc SCENARIO --runs {}\n",
               deck.monte_runs, deck.monte_seed, deck.monte_runs);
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

// Quotes a string for the POSIX shell.
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// plot: trajectory traces of a run directory, drawn by tools/rocket6_plot.py with Debian's
// /usr/bin/python3 (which sees python3-matplotlib). ROCKET6_PLOT_SCRIPT overrides the script.
int Plot(const std::string& run_dir) {
  const char* env = std::getenv("ROCKET6_PLOT_SCRIPT");
  const std::string script = env != nullptr ? env : ROCKET6_PLOT_SCRIPT;
  if (!std::filesystem::is_regular_file(script)) {
    fmt::print(stderr, "rocket6: error: plot script not found: {}\n", script);
    return 1;
  }
  const int status =
      std::system(("/usr/bin/python3 " + ShellQuote(script) + " " + ShellQuote(run_dir)).c_str());
  if (status == -1 || !WIFEXITED(status)) return 1;
  return WEXITSTATUS(status);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rocket6: six-degree-of-freedom simulation of a three-stage solid booster's ascent to "
      "orbit.\nExit status: 0 success, 2 bad input (one message naming file:line:column and key), "
      "3 run failed, 1 other error."};
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run one trajectory; write trajectory.csv, summary.json and scenario_effective.yaml.");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML; see docs/scenarios.md)")
      ->required();
  run_cmd->add_option("--out,-o", run.out_dir,
                      "Output directory (default out/<scenario name>); replaced whole, only "
                      "after a run has finished");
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
  run_cmd->add_option("--mc-run", run.mc_run,
                      "Replay run K of a Monte Carlo campaign ('rocket6 mc'): the same draws and "
                      "noise, with full outputs. Without --mc-run and --seed, dispersed values "
                      "take their means");
  run_cmd->add_option("--seed", run.seed,
                      "Master seed of the campaign to replay (default: simulation.seed); alone, "
                      "replays its run 0");
  run_cmd->add_flag("--lenient", run.lenient,
                    "For a CADAC input deck (.asc or first word TITLE, see docs/cadac_decks.md): "
                    "unknown deck variables are warnings, not errors");

  ImportOptions import;
  CLI::App* import_cmd = app.add_subcommand(
      "import-cadac",
      "Translate an original CADAC ROCKET6 input deck (input_insertion.asc) into a rocket6 "
      "scenario (docs/cadac_decks.md); a deck with several vehicles gives OUT_1.yaml, ...");
  import_cmd->add_option("deck", import.deck, "CADAC input deck (.asc)")->required();
  import_cmd->add_option("--out,-o", import.out, "Scenario file to write (YAML)")->required();
  import_cmd->add_flag("--lenient", import.lenient,
                       "Unknown deck variables are warnings, not errors");

  McOptions mc;
  CLI::App* mc_cmd = app.add_subcommand(
      "mc",
      "Monte Carlo campaign: fly the scenario --runs times with its dispersions drawn anew for "
      "each run; write runs.csv, statistics.json, campaign.json and traces/ into --out.");
  mc_cmd->add_option("scenario", mc.scenario, "Scenario file (YAML; see docs/scenarios.md)")
      ->required();
  mc_cmd->add_option("--runs,-n", mc.runs, "Number of runs")
      ->required()
      ->check(CLI::Range(1, 100000000));
  mc_cmd->add_option("--seed", mc.seed,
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
  mc_cmd->add_option("--step", mc_step, kStepHelp)->check(CLI::Range(1e-6, 1.0));
  mc_cmd->add_option("--integrator", mc_integrator, kIntegratorHelp)
      ->check(CLI::IsMember({"rk4", "heun"}));
  mc_cmd->add_flag("--quiet,-q", mc.quiet, "No progress and no summary");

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

  std::string plot_dir;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw the trajectory traces of a run directory into RUN_DIR/trajectory.png; of a "
      "campaign directory ('rocket6 mc'), the insertion scatter with its 50 % error ellipse and "
      "the flight path angle histogram into DIR/insertion_errors.png and the first runs' traces "
      "into DIR/traces.png (matplotlib, via /usr/bin/python3).");
  plot_cmd->add_option("run_dir", plot_dir, "Output directory of 'rocket6 run' or 'rocket6 mc'")
      ->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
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

  try {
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
    if (*import_cmd) return ImportCadac(import);
    if (*aero_cmd) return ConvertDeck(rocket6::cadac::DeckKind::kSlvAero, aero);
    if (*weather_cmd) return ConvertDeck(rocket6::cadac::DeckKind::kWallopsWeather, weather);
    if (*plot_cmd) return Plot(plot_dir);
  } catch (const rocket6::core::InputError& e) {
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return kExitInputError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rocket6: error: {}\n", OneLine(e.what()));
    return 1;
  }
  return 0;
}
