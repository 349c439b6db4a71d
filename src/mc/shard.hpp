// Shards: a campaign cut into N parts flown apart (a job array's tasks), each into its own
// directory, then merged into the files one process would have written.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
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

// What a merge of shards checks and does whatever the shards hold (mc-merge's campaigns and
// sweeps alike); `what` names the merged result in the messages ("campaign", "sweep").

/// Refuses (core::InputError) an out_dir that is one of the shard directories or inside one:
/// the merged result goes into a directory of its own (a shard's --resume would find files no
/// shard writes there).
void RefuseOutInsideShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                           const std::string& what);
/// Refuses a set of shards that is not each of the `count` shards once: `shards` holds each
/// given directory with its shard index. Throws core::InputError naming the shard given twice
/// (with both directories), or out_dir for the first shard missing.
void RefuseIncompleteShardSet(const std::vector<std::pair<int64_t, std::string>>& shards,
                              int64_t count, const std::string& out_dir, const std::string& what);
/// Flushes a written file to the disk (open, fsync, close) before it is renamed into place;
/// throws std::runtime_error "error syncing FILE".
void SyncFile(const std::string& file);

}  // namespace rocket6::mc
