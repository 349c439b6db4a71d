// Shards: a campaign cut into N parts flown apart (a job array's tasks), each into its own
// directory, then merged into the files one process would have written.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mc/run_queue.hpp"

namespace rocket6::mc {

/// Shard `index` of `count` (0 <= index < count).
struct Shard {
  int64_t index = 0;
  int64_t count = 1;
};

/// "I/N" as given to --shard. Throws core::InputError naming the option for anything else,
/// and for N larger than the campaign's runs.
Shard ParseShard(const std::string& text, int64_t runs);

/// The runs of a shard: the contiguous block [floor(I R / N), floor((I + 1) R / N)) of the R
/// runs, so that the shards in order are the campaign in order, and their sizes differ by at
/// most one. All the runs without a shard.
RunRange ShardRuns(int64_t runs, const std::optional<Shard>& shard);

/// rocket6 mc-merge: checks that the directories are the complete shards of one campaign
/// (same scenario fingerprint, master seed, runs and shard count; each shard once, none
/// missing; each runs.csv whole and with this campaign's header, runs and seeds) and writes
/// into out_dir the runs.csv and statistics.json one process would have written (the same
/// bytes), with campaign.json, scenario_effective.yaml and the shards' traces/. Throws
/// core::InputError naming the directory at fault; out_dir must not hold a runs.csv.
struct MergeResult {
  int64_t runs = 0;
  int64_t shards = 0;
  nlohmann::json statistics;
};
MergeResult MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace rocket6::mc
