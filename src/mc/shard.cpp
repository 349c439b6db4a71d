#include "mc/shard.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "mc/campaign.hpp"
#include "mc/campaign_statistics.hpp"
#include "mc/run_table.hpp"
#include "output/output_place.hpp"
#include "runner/runner.hpp"

namespace rocket6::mc {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void Refuse(const fs::path& where, const std::string& why) {
  throw core::InputError({where.string(), 0, 0, ""}, why);
}

std::optional<int64_t> WholeNumber(const std::string& s) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// What every shard of one campaign shares, from its campaign.json.
struct ShardInfo {
  fs::path dir;
  CampaignFile file;
  Shard shard;
};

ShardInfo ReadShard(const fs::path& dir) {
  ShardInfo s;
  s.dir = dir;
  const fs::path file = dir / "campaign.json";
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) {
    Refuse(file, "cannot read it: not a campaign shard's directory?");
  }
  s.file = ReadCampaignFile(file.string(), "not a campaign shard's campaign.json");
  if (!s.file.shard) Refuse(file, "not a shard: flown without --shard");
  s.shard = *s.file.shard;
  return s;
}

// Appends the rows of a shard's runs.csv to `out` after checking them: the shard's runs, in
// order, with the campaign's seeds, all of them.
void CopyShardRows(const ShardInfo& s, const std::string& header, std::ofstream& out) {
  const fs::path file = s.dir / "runs.csv";
  if (!fs::exists(file)) Refuse(file, "missing: the shard has not been flown");
  RunTableReader reader(file.string());
  if (fmt::format("{}", fmt::join(reader.columns(), ",")) != header) {
    Refuse(file, "its header differs from the first shard's: not the same campaign");
  }
  const RunRange range = s.file.range;
  std::vector<std::string> row;
  int64_t k = range.begin;
  while (reader.Next(row)) {
    if (reader.line().empty() || reader.line() == "\r") {
      throw core::InputError({file.string(), static_cast<int>(reader.rows()) + 1, 0, ""},
                             "a blank line; runs.csv holds only its header and one row per run "
                             "(remove the blank lines)");
    }
    const std::string seed = fmt::format("{}", runner::RunSeed(s.file.master_seed, k));
    if (k >= range.end || row.size() != reader.columns().size() || WholeNumber(row[0]) != k ||
        row[1] != seed) {
      Refuse(file, fmt::format("line {} is not run {} of master seed {} (seed {})",
                               reader.rows() + 1, k, s.file.master_seed, seed));
    }
    out << reader.line() << '\n';
    ++k;
  }
  if (k != range.end) {
    Refuse(file, fmt::format("holds {} of the shard's {} runs: finish it with --resume first",
                             k - range.begin, range.size()));
  }
}

}  // namespace

Shard ParseShard(const std::string& text, int64_t runs) {
  const auto slash = text.find('/');
  const auto index = WholeNumber(text.substr(0, slash));
  const auto count =
      slash == std::string::npos ? std::nullopt : WholeNumber(text.substr(slash + 1));
  if (!index || !count || *count < 1 || *index < 0 || *index >= *count) {
    throw core::InputError({"--shard", 0, 0, ""},
                           fmt::format("'{}' is not I/N with 0 <= I < N (shard I of N)", text));
  }
  if (*count > runs) {
    throw core::InputError(
        {"--shard", 0, 0, ""},
        fmt::format("{} shards of {} runs: at most one shard a run", *count, runs));
  }
  return {*index, *count};
}

RunRange ShardRuns(int64_t runs, const std::optional<Shard>& shard) {
  if (!shard) return {0, runs};
  // R <= 1e8 and N <= R: I R fits in 64 bits.
  return {shard->index * runs / shard->count, (shard->index + 1) * runs / shard->count};
}

namespace {

// What a merge made, undone when it is refused or fails: the temporary runs.csv, and the
// directory when the merge created it (else the marker and lock it added), so that a refused
// merge leaves the place as it found it.
class MergeLeftovers {
 public:
  explicit MergeLeftovers(fs::path out) : out_(std::move(out)) {}
  MergeLeftovers(const MergeLeftovers&) = delete;
  MergeLeftovers& operator=(const MergeLeftovers&) = delete;
  ~MergeLeftovers() {
    if (done_) return;
    std::error_code ec;
    for (const auto& f : files_) fs::remove(f, ec);
    if (created_dir_) fs::remove(out_, ec);  // only when empty: never a file of another's
  }
  void CreatedDirectory() { created_dir_ = true; }
  void Made(const fs::path& file) { files_.push_back(file); }
  void Keep(const fs::path& file) {
    files_.erase(std::remove(files_.begin(), files_.end(), file), files_.end());
  }
  void Done() { done_ = true; }

 private:
  fs::path out_;
  std::vector<fs::path> files_;
  bool created_dir_ = false;
  bool done_ = false;
};

// A trace of a finished run (run_<k>.csv); a killed shard's run_<k>.csv.partial and anything
// else in traces/ are not the campaign's.
bool IsRunTrace(const fs::path& p) {
  const std::string n = p.filename().string();
  if (n.rfind("run_", 0) != 0 || p.extension() != ".csv") return false;
  const std::string k = n.substr(4, n.size() - 8);
  return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

void RefuseOutInsideShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                           const std::string& what) {
  for (const auto& d : shard_dirs) {
    if (output::PathWithin(out_dir, d)) {
      Refuse(
          out_dir,
          fmt::format("is {} {}: the merged {} goes into a directory of its own (use another "
                      "--out)",
                      output::PathWithin(d, out_dir) ? "the shard" : "inside the shard", d, what));
    }
  }
}

void RefuseIncompleteShardSet(const std::vector<std::pair<int64_t, std::string>>& shards,
                              int64_t count, const std::string& out_dir, const std::string& what) {
  std::map<int64_t, const std::string*> by_index;
  for (const auto& [index, dir] : shards) {
    const auto [it, fresh] = by_index.emplace(index, &dir);
    if (!fresh) {
      Refuse(dir, fmt::format("shard {}/{} given twice (also {})", index, count, *it->second));
    }
  }
  for (int64_t i = 0; i < count; ++i) {
    if (by_index.count(i) == 0) {
      Refuse(out_dir, fmt::format("shard {}/{} of the {} is missing", i, count, what));
    }
  }
}

void SyncFile(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error(fmt::format("error syncing {}", file));
}

MergeResult MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) Refuse(out_dir, "no shard directories to merge");
  RefuseOutInsideShards(shard_dirs, out_dir, "campaign");
  std::vector<ShardInfo> shards;
  for (const auto& d : shard_dirs) shards.push_back(ReadShard(d));
  // One campaign: the first shard's scenario, seed, runs and shard count for all.
  const ShardInfo& first = shards.front();
  std::map<int64_t, const ShardInfo*> by_index;
  for (const auto& s : shards) {
    const fs::path file = s.dir / "campaign.json";
    if (s.file.fingerprint != first.file.fingerprint) {
      Refuse(file, fmt::format("its scenario (or --set options) differ from those of {}",
                               first.dir.string()));
    }
    if (s.file.data_files && first.file.data_files) {
      // By contents, as --resume compares them: the shards may name the files by other paths.
      std::vector<std::string> theirs;
      for (const auto& d : *first.file.data_files) theirs.push_back(d.fnv1a64);
      std::sort(theirs.begin(), theirs.end());
      for (const auto& d : *s.file.data_files) {
        const auto it = std::lower_bound(theirs.begin(), theirs.end(), d.fnv1a64);
        if (it == theirs.end() || *it != d.fnv1a64) {
          throw core::InputError(
              {file.string(), 0, 0, "data_files"},
              fmt::format("the shard flew {} with other contents than {} did: not the same "
                          "campaign",
                          d.file, first.dir.string()));
        }
        theirs.erase(it);
      }
      if (!theirs.empty()) {
        throw core::InputError({file.string(), 0, 0, "data_files"},
                               fmt::format("the shard read {} data files, {} read {}: not the "
                                           "same campaign",
                                           s.file.data_files->size(), first.dir.string(),
                                           first.file.data_files->size()));
      }
    }
    if (s.file.master_seed != first.file.master_seed || s.file.runs != first.file.runs ||
        s.shard.count != first.shard.count) {
      Refuse(file, fmt::format("master seed {}, {} runs in {} shards: {} has {}, {} in {}",
                               s.file.master_seed, s.file.runs, s.shard.count, first.dir.string(),
                               first.file.master_seed, first.file.runs, first.shard.count));
    }
    by_index.emplace(s.shard.index, &s);
  }
  std::vector<std::pair<int64_t, std::string>> given;
  for (const auto& s : shards) given.emplace_back(s.shard.index, s.dir.string());
  RefuseIncompleteShardSet(given, first.shard.count, out_dir, "campaign");

  const fs::path out(out_dir);
  const fs::path runs_csv = out / "runs.csv";
  const auto already = [&] {
    if (fs::exists(fs::symlink_status(runs_csv))) {
      Refuse(runs_csv, "a campaign is already here: use another --out, or remove it");
    }
  };
  already();
  // As a campaign's: a new directory or a campaign's own, never one of the user's; the shards'
  // files are inputs it may not hold.
  std::vector<std::string> inputs;
  for (const auto& s : shards) {
    inputs.push_back((s.dir / "campaign.json").string());
    inputs.push_back((s.dir / "runs.csv").string());
  }
  // Another merge that has just made the directory (its lock file made, its marker not yet
  // written) is the reason a check fails, not a file of the user's: said so. Such a merge
  // writes its marker within moments, after which the check passes and the lock below refuses
  // this merge, naming the other; so a check that fails beside a lock file is made once more
  // after a moment (CI saw the loser of two merges report the other's lock file as the user's).
  // Then the probe throws the lock's message while another merge holds it.
  for (int attempt = 0;; ++attempt) {
    try {
      output::CheckResultDirectory(out_dir, output::ResultKind::kCampaign, inputs, false);
      break;
    } catch (const core::InputError&) {
      std::error_code ec;
      if (!fs::is_regular_file(fs::symlink_status(out / ".rocket6.lock", ec))) throw;
      if (attempt == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      const output::DirectoryLock probe(out_dir, "mc-merge");
      throw;
    }
  }
  MergeLeftovers leftovers(out);
  std::error_code mkdir_ec;
  if (fs::create_directories(out, mkdir_ec)) leftovers.CreatedDirectory();
  if (mkdir_ec) {
    Refuse(out, fmt::format("cannot create the campaign directory: {}", mkdir_ec.message()));
  }
  const bool had_lock = fs::exists(fs::symlink_status(out / ".rocket6.lock"));
  // One merge at a time: a second one into the same --out is refused, naming the first. The
  // lock is taken before the marker is written, so that a second merge that finds the
  // directory half made finds it locked too (above).
  const output::DirectoryLock lock(out_dir, "mc-merge");
  if (!had_lock) leftovers.Made(out / ".rocket6.lock");
  already();  // a merge that ended while this one waited for nothing: it won
  if (!fs::exists(out / output::kMarkerFile)) {
    leftovers.Made(out / output::kMarkerFile);
    config::WriteFileAtomically((out / output::kMarkerFile).string(),
                                output::MarkerText(output::ResultKind::kCampaign));
  }
  // runs.csv appears whole: written beside it (under a temporary name of this process,
  // .*.tmp-*), then renamed.
  const fs::path partial = out / fmt::format(".runs.csv.tmp-{}", ::getpid());
  leftovers.Made(partial);
  {
    std::ofstream csv(partial, std::ios::binary | std::ios::trunc);
    if (!csv) throw std::runtime_error(fmt::format("cannot write {}", partial.string()));
    RunTableReader head((first.dir / "runs.csv").string());
    const std::string header = fmt::format("{}", fmt::join(head.columns(), ","));
    csv << header << '\n';
    for (const auto& [index, s] : by_index) CopyShardRows(*s, header, csv);
    csv.flush();
    if (!csv) throw std::runtime_error(fmt::format("error writing {}", partial.string()));
  }
  SyncFile(partial.string());
  fs::rename(partial, runs_csv);
  leftovers.Keep(partial);
  leftovers.Keep(out / output::kMarkerFile);
  leftovers.Keep(out / ".rocket6.lock");
  leftovers.Done();

  MergeResult result;
  result.runs = first.file.runs;
  result.shards = first.shard.count;
  result.statistics = CampaignStatisticsOfFile(runs_csv.string());
  config::WriteFileAtomically((out / "statistics.json").string(), result.statistics.dump(2) + "\n");
  // The shards' own files: the same scenario in each, and the traces of the first runs.
  for (const char* name : {"scenario_effective.yaml", "imported_scenario.yaml"}) {
    if (fs::exists(first.dir / name)) {
      fs::copy_file(first.dir / name, out / name, fs::copy_options::overwrite_existing);
    }
  }
  for (const auto& [index, s] : by_index) {
    if (!fs::is_directory(s->dir / "traces")) continue;
    fs::create_directories(out / "traces");
    for (const auto& e : fs::directory_iterator(s->dir / "traces")) {
      if (!IsRunTrace(e.path()) || !e.is_regular_file()) continue;
      fs::copy_file(e.path(), out / "traces" / e.path().filename(),
                    fs::copy_options::overwrite_existing);
    }
  }
  nlohmann::json cj = first.file.json;
  cj["shard"] = nullptr;
  cj["merged_from"] = nlohmann::json::array();
  for (const auto& [index, s] : by_index)
    cj["merged_from"].push_back(fs::absolute(s->dir).string());
  cj["completed"] = result.statistics["completed"];
  cj["failed"] = result.statistics["failed"];
  for (const char* k : {"wall_time_s", "peak_rss_kib", "ran_in_this_invocation", "threads"}) {
    cj.erase(k);
  }
  config::WriteFileAtomically((out / "campaign.json").string(), cj.dump(2) + "\n");
  return result;
}

}  // namespace rocket6::mc
