// Replay of one run of a campaign: run K flown again alone, with the campaign's own scenario
// and settings (campaign.json), through the runner, its full outputs in a run directory, and
// its result checked against the campaign's runs.csv row.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "output/output_place.hpp"
#include "runner/runner.hpp"

namespace rocket6::mc {

struct ReplayOptions {
  std::string campaign_dir;  ///< a directory of 'rocket6 mc'
  int64_t run = 0;           ///< K
  std::string out_dir;       ///< default: out/<campaign directory's name>_run<K>
  bool overwrite = false;    ///< as rocket6 run --overwrite
  /// The load settings of the front end (data_dir, on_warning); the file, overrides and
  /// physics come from campaign.json.
  runner::Source base;
  output::InterruptCleanup* interrupt = nullptr;
};

struct ReplayResult {
  runner::Flight flight;
  std::string out_dir;
  std::string scenario_file;  ///< the file flown (campaign.json's)
  std::string row;            ///< the replayed run's runs.csv row, as the campaign builds it
  /// The campaign's row of run K; none when runs.csv does not hold it yet (an interrupted
  /// campaign).
  std::optional<std::string> campaign_row;
  /// The columns whose cells differ between row and campaign_row (empty when they match).
  std::vector<std::string> differing;
};

/// Reads campaign.json (scenario, overrides with --step and --integrator, physics, master
/// seed, runs, shard), loads the scenario through runner::Load, checks that it is still the
/// one the campaign flew (the fingerprint), samples run K with its seed and flies it with
/// runner::FlyToDirectory. Throws core::InputError for a directory that is not a campaign's,
/// a damaged campaign.json, a scenario missing or changed since, or K outside the campaign.
ReplayResult ReplayCampaignRun(const ReplayOptions& options);

}  // namespace rocket6::mc
