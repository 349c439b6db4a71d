#include "mc/shard.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "config/text_file.hpp"
#include "core/error.hpp"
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

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) Refuse(file, "cannot read it: not a campaign shard's directory?");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception&) {
    Refuse(file, "not valid JSON");
  }
}

// What every shard of one campaign shares, from its campaign.json.
struct ShardInfo {
  fs::path dir;
  nlohmann::json campaign;
  std::string fingerprint;
  uint64_t master_seed = 0;
  int64_t runs = 0;
  Shard shard;
};

ShardInfo ReadShard(const fs::path& dir) {
  ShardInfo s;
  s.dir = dir;
  const fs::path file = dir / "campaign.json";
  s.campaign = ReadJson(file);
  const auto& j = s.campaign;
  try {
    s.fingerprint = j.at("scenario_fingerprint").get<std::string>();
    s.master_seed = j.at("master_seed").get<uint64_t>();
    s.runs = j.at("runs").get<int64_t>();
    if (j.at("shard").is_null()) Refuse(file, "not a shard: flown without --shard");
    s.shard.index = j.at("shard").at("index").get<int64_t>();
    s.shard.count = j.at("shard").at("count").get<int64_t>();
  } catch (const nlohmann::json::exception& e) {
    Refuse(file, fmt::format("not a campaign shard's campaign.json ({})", e.what()));
  }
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
  const RunRange range = ShardRuns(s.runs, s.shard);
  std::vector<std::string> row;
  int64_t k = range.begin;
  while (reader.Next(row)) {
    const std::string seed = fmt::format("{}", runner::RunSeed(s.master_seed, k));
    if (k >= range.end || row.size() != reader.columns().size() || WholeNumber(row[0]) != k ||
        row[1] != seed) {
      Refuse(file, fmt::format("line {} is not run {} of master seed {} (seed {})",
                               reader.rows() + 1, k, s.master_seed, seed));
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

MergeResult MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) Refuse(out_dir, "no shard directories to merge");
  std::vector<ShardInfo> shards;
  for (const auto& d : shard_dirs) shards.push_back(ReadShard(d));
  // One campaign: the first shard's scenario, seed, runs and shard count for all.
  const ShardInfo& first = shards.front();
  std::map<int64_t, const ShardInfo*> by_index;
  for (const auto& s : shards) {
    const fs::path file = s.dir / "campaign.json";
    if (s.fingerprint != first.fingerprint) {
      Refuse(file, fmt::format("its scenario (or --set options) differ from those of {}",
                               first.dir.string()));
    }
    if (s.master_seed != first.master_seed || s.runs != first.runs ||
        s.shard.count != first.shard.count) {
      Refuse(file, fmt::format("master seed {}, {} runs in {} shards: {} has {}, {} in {}",
                               s.master_seed, s.runs, s.shard.count, first.dir.string(),
                               first.master_seed, first.runs, first.shard.count));
    }
    const auto [it, fresh] = by_index.emplace(s.shard.index, &s);
    if (!fresh) {
      Refuse(s.dir, fmt::format("shard {}/{} given twice (also {})", s.shard.index, s.shard.count,
                                it->second->dir.string()));
    }
  }
  for (int64_t i = 0; i < first.shard.count; ++i) {
    if (by_index.count(i) == 0) {
      Refuse(out_dir, fmt::format("shard {}/{} of the campaign is missing", i, first.shard.count));
    }
  }

  const fs::path out(out_dir);
  const fs::path runs_csv = out / "runs.csv";
  if (fs::exists(runs_csv)) {
    Refuse(runs_csv, "a campaign is already here: use another --out, or remove it");
  }
  // As a campaign's: a new directory or a campaign's own, never one of the user's.
  output::CheckResultDirectory(out_dir, output::ResultKind::kCampaign, {}, false);
  fs::create_directories(out);
  if (!fs::exists(out / output::kMarkerFile)) {
    config::WriteFileAtomically((out / output::kMarkerFile).string(),
                                output::MarkerText(output::ResultKind::kCampaign));
  }
  // runs.csv appears whole: written beside it (under a temporary name, .*.tmp-*), then
  // renamed.
  const fs::path partial = out / ".runs.csv.tmp-merging";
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
  {
    const int fd = ::open(partial.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      throw std::runtime_error(fmt::format("error syncing {}", partial.string()));
    }
    ::close(fd);
  }
  fs::rename(partial, runs_csv);

  MergeResult result;
  result.runs = first.runs;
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
      fs::copy_file(e.path(), out / "traces" / e.path().filename(),
                    fs::copy_options::overwrite_existing);
    }
  }
  nlohmann::json cj = first.campaign;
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
