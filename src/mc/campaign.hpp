// Monte Carlo campaigns: one scenario flown many times, each run a pure function of (scenario,
// master seed, run index), on a pool of threads, with results written as they are known.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mc/campaign_statistics.hpp"
#include "mc/run_queue.hpp"
#include "mc/run_table.hpp"
#include "mc/shard.hpp"
#include "output/output_place.hpp"
#include "scenario/scenario_loader.hpp"

namespace rocket6::mc {

/// What is flown: the scenario template `runs` times; run k has the seed
/// runner::RunSeed(master_seed, k) and its own draws (runner::FlyCampaignRun).
struct CampaignSpec {
  const scenario::ScenarioTemplate* scenario = nullptr;  ///< outlives the campaign
  std::string scenario_file;           ///< the scenario's file, for campaign.json and messages
  std::vector<std::string> overrides;  ///< its --set options, for campaign.json and --resume
  /// A deck's translation, kept beside the results as imported_scenario.yaml; may be empty.
  std::string translation;
  uint64_t master_seed = 1;
  int64_t runs = 0;
  std::optional<Shard> shard;  ///< fly only this shard's runs (mc::ShardRuns)
  /// A deck's --physics ("original" or "rocket6"), for campaign.json and replay; empty for a
  /// YAML scenario.
  std::string physics;
};

struct CampaignOptions {
  CampaignSpec spec;
  std::string out_dir;
  int threads = 0;         ///< 0: the hardware's concurrency
  bool resume = false;     ///< continue the campaign in out_dir
  int64_t trace_runs = 5;  ///< keep the trajectories of runs 0 .. trace_runs - 1
  bool show_progress = true;
  std::vector<std::string> inputs;  ///< files the campaign may not replace (the scenario, data)
  output::InterruptCleanup* interrupt = nullptr;  ///< says on a signal how many runs are on disk
  /// Other processes flying runs too (MPI ranks), driven by this one; may be null.
  RemoteWorkers* remote = nullptr;
  /// When it becomes true (may be null): no further run is started, the finished rows in
  /// order are written (the campaign resumes from them), and RunCampaign throws
  /// runner::Interrupted.
  const std::atomic<bool>* cancel = nullptr;
  std::string program = "rocket6";  ///< the command that resumes it (argv[0])
};

/// The command that continues this campaign (rocket6 mc ... --resume), every setting spelled
/// out; printed when the campaign is interrupted and kept in campaign.json.
std::string ResumeCommand(const CampaignOptions& options);

/// Hash of what a campaign flies (the effective mean configuration and the overrides), kept
/// in campaign.json: --resume and replay refuse a scenario changed since.
std::string ScenarioFingerprint(const scenario::LoadedScenario& nominal,
                                const std::vector<std::string>& overrides);

/// One data file a scenario read (a table, a weather or wind table, a DAVE-ML model) and the
/// FNV-1a 64 hash of its bytes, as hex: the fingerprint above sees the file names the scenario
/// gives, not what the files hold, so campaign.json keeps these too ("data_files").
struct DataFileDigest {
  std::string file;
  std::string fnv1a64;
};

/// The digests of every data file `scenario` read, in the order of its data_files(). A file
/// that cannot be read any more is refused (core::InputError naming it).
std::vector<DataFileDigest> DataFileDigests(const scenario::ScenarioTemplate& scenario);

/// Refuses (core::InputError naming the data file) data files whose contents are not those a
/// campaign recorded: the first of `now` whose digest is not among `recorded`, or, when the
/// scenario reads fewer files, the campaign's file `campaign_json` ("the scenario's data files
/// changed"). The comparison is by contents, not by name: a campaign resumed from another
/// directory names the same files by other paths. `why` ends the message.
void CheckDataFiles(const std::vector<DataFileDigest>& recorded,
                    const std::vector<DataFileDigest>& now, const std::string& campaign_json,
                    const std::string& why);

/// A campaign.json read back, every field it is used for checked: a missing file, one that
/// is not a regular file (a FIFO is refused without blocking), text that is not JSON, and a
/// field of the wrong type or outside its range are core::InputError naming the file and the
/// field, with what was expected and `why` (what cannot be done without it).
struct CampaignFile {
  nlohmann::json json;  ///< the whole file
  std::string scenario;
  std::vector<std::string> overrides;
  std::string physics;  ///< "original", "rocket6", or empty (a YAML scenario)
  uint64_t master_seed = 0;
  int64_t runs = 0;  ///< 1 .. runner::kMaxCampaignRuns
  std::string fingerprint;
  std::optional<Shard> shard;  ///< its first_run and end_run checked against ShardRuns
  RunRange range;              ///< the runs it holds: the shard's, or all
  /// The data files' digests; none in a campaign written before rocket6 kept them.
  std::optional<std::vector<DataFileDigest>> data_files;
};
CampaignFile ReadCampaignFile(const std::string& file, const std::string& why);

/// The scenario a campaign.json (`j`, read from `campaign_json`) names: its absolute path
/// when recorded and present (a replay or resume from another directory), else the name as
/// given (relative to where mc was started); neither found is a core::InputError.
std::string ScenarioOfCampaign(const nlohmann::json& j, const std::string& campaign_json);

struct CampaignResult {
  int64_t runs = 0;  ///< of this shard, with --shard
  int64_t ran = 0;   ///< flown by this invocation (the others were in runs.csv)
  int threads = 0;   ///< in all processes
  double wall_time_s = 0.0;
  nlohmann::json statistics;
  /// The campaign's figures (insertion_errors.png, traces.png) found at its end, drawn from
  /// results this invocation changed: removed, so that none shows fewer runs than runs.csv
  /// holds; a front end that draws figures redraws them.
  bool removed_figures = false;
};

/// Flies the campaign into out_dir:
///  - runs.csv: header, then one row per run in run-index order; a row is written and
///    fsync'ed as soon as it and every row before it are known, so a killed campaign loses
///    at most the finished runs still waiting for an earlier one;
///  - statistics.json (CampaignStatistics of runs.csv as written), campaign.json (seed,
///    runs, threads, wall time, scenario), scenario_effective.yaml (the mean values),
///    traces/run_<k>.csv (trajectories of the first trace_runs runs).
/// An existing runs.csv is an error unless resume; with resume, its header must match this
/// campaign's, its rows must be runs 0, 1, ... (a shard's: its first run, ...) with this
/// master seed's run seeds, and only the missing runs are flown, so the file ends exactly as
/// an uninterrupted campaign's. Runs are flown on `threads` threads and, with `remote`, by the
/// remote workers too; runs.csv is read a row at a time and the finished rows waiting for an
/// earlier one are bounded, so memory does not grow with the runs.
/// Throws core::InputError for a runs.csv of another campaign, a missing or damaged
/// campaign.json, rows that are not results, a directory that is not a campaign's, and a
/// campaign another process is writing (one writer per directory: an advisory lock). A run
/// whose trace could not be written ends the campaign with core::OutputError after the rows
/// before it; it is not recorded, and --resume flies it again.
CampaignResult RunCampaign(const CampaignOptions& options);

/// Throws core::InputError when dir holds a campaign's runs.csv: a campaign started there
/// without --resume (RunCampaign's refusal, which mc's request makes before it loads the
/// scenario and designs its ascent).
void RefuseCampaignWithoutResume(const std::filesystem::path& dir);

/// The campaign's counts and the mean and sigma of its insertion errors, for the console.
void PrintCampaignSummary(std::FILE* out, const CampaignSpec& spec, const CampaignResult& result,
                          const std::string& out_dir);

}  // namespace rocket6::mc
