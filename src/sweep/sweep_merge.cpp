// rocket6 mc-merge of a sweep's shards (rocket6 sweep --shard I/N): point k is row k / N of
// shard k mod N's sweep.csv, so the merged table is the shards' rows taken in turn, checked
// as they are copied, then renamed into place whole.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "mc/commands.hpp"
#include "mc/run_table.hpp"
#include "mc/shard.hpp"
#include "output/output_place.hpp"
#include "output/plot.hpp"
#include "sweep/sweep.hpp"

namespace rocket6::sweep {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void Refuse(const fs::path& where, const std::string& why, int line = 0) {
  throw core::InputError({where.string(), line, 0, ""}, why);
}

// What a shard says of itself, from its sweep.json.
struct ShardDir {
  fs::path dir;
  nlohmann::json json;  ///< without threads, ranks and shard: what every shard shares
  mc::Shard shard;
};

ShardDir ReadShardDir(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) {
    Refuse(file, "cannot read it: not a sweep shard's directory?");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(config::ReadWholeFile(file.string()));
  } catch (const nlohmann::json::exception&) {
    Refuse(file, "is not a sweep's sweep.json (not JSON)");
  }
  if (!j.is_object() || !j.contains("fingerprint") || !j.contains("axes")) {
    Refuse(file, "is not a sweep's sweep.json (no fingerprint or axes)");
  }
  const nlohmann::json s = j.value("shard", nlohmann::json());
  if (!s.is_object() || !s.value("index", nlohmann::json()).is_number_integer() ||
      !s.value("count", nlohmann::json()).is_number_integer()) {
    Refuse(file, "not a shard: flown without --shard");
  }
  ShardDir d{dir, j, {s["index"].get<int64_t>(), s["count"].get<int64_t>()}};
  for (const char* how : {"threads", "ranks", "shard"}) d.json.erase(how);
  return d;
}

// The first key whose value differs between two shards' sweep.json (the scenario's path may:
// the shards may have been flown from other directories).
std::string DifferingKey(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : a.items()) {
    if (key != "scenario" && (!b.contains(key) || b[key] != value)) return key;
  }
  for (const auto& [key, value] : b.items()) {
    if (key != "scenario" && !a.contains(key)) return key;
  }
  return "";
}

// What a merge made, undone when it is refused or fails: so that a refused merge leaves the
// place as it found it.
class Leftovers {
 public:
  explicit Leftovers(fs::path out) : out_(std::move(out)) {}
  Leftovers(const Leftovers&) = delete;
  Leftovers& operator=(const Leftovers&) = delete;
  ~Leftovers() {
    if (done_) return;
    std::error_code ec;
    for (const auto& f : files_) fs::remove(f, ec);
    if (created_dir_) fs::remove(out_, ec);  // only when empty: never a file of another's
  }
  void CreatedDirectory() { created_dir_ = true; }
  void Made(const fs::path& file) { files_.push_back(file); }
  void Done() { done_ = true; }

 private:
  fs::path out_;
  std::vector<fs::path> files_;
  bool created_dir_ = false;
  bool done_ = false;
};

// Writes the merged table into `partial`: each point's row from its shard, checked (the
// point's first cells, the header's number of cells), each shard holding exactly its points.
void WriteMergedTable(const std::map<int64_t, const ShardDir*>& by_index,
                      const std::vector<Axis>& axes, int64_t points, const fs::path& partial) {
  const auto n = static_cast<int64_t>(by_index.size());
  std::vector<std::ifstream> in;
  std::vector<fs::path> files;
  std::vector<int64_t> lines;
  std::string header, line;
  for (const auto& [index, s] : by_index) {
    files.push_back(s->dir / "sweep.csv");
    in.emplace_back(files.back(), std::ios::binary);
    lines.push_back(1);
    if (!in.back() || !std::getline(in.back(), line) || in.back().eof()) {
      Refuse(files.back(), "missing or empty: the shard has not been flown");
    }
    if (header.empty()) header = line;
    if (line != header) {
      Refuse(
          files.back(),
          fmt::format("its header differs from {}'s: not the same sweep", files.front().string()),
          1);
    }
  }
  const std::size_t columns = mc::SplitCsvLine(header).size();
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", partial.string()));
  out << header << '\n';
  for (int64_t k = 0; k < points; ++k) {
    const auto i = static_cast<std::size_t>(k % n);
    const int64_t shard_points = ShardPointCount(points, mc::Shard{k % n, n});
    if (!std::getline(in[i], line) || in[i].eof()) {
      Refuse(files[i], fmt::format("holds {} of the shard's {} points: finish it with --resume "
                                   "first",
                                   k / n, shard_points));
    }
    ++lines[i];
    const std::string first = PointPrefix(axes, k);
    if (line.rfind(first, 0) != 0 || mc::SplitCsvLine(line).size() != columns) {
      Refuse(files[i],
             fmt::format("expected point {} ('{}...') with {} cells, found '{}'", k, first, columns,
                         line.substr(0, std::min<std::size_t>(line.size(), 80))),
             static_cast<int>(lines[i]));
    }
    out << line << '\n';
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (std::getline(in[i], line)) {
      Refuse(files[i], "more rows than the shard's points", static_cast<int>(lines[i] + 1));
    }
  }
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("error writing {}", partial.string()));
  out.close();
  mc::SyncFile(partial.string());
}

}  // namespace

int64_t MergeSweepShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) Refuse(out_dir, "no shard directories to merge");
  mc::RefuseOutInsideShards(shard_dirs, out_dir, "sweep");
  std::vector<ShardDir> shards;
  for (const auto& d : shard_dirs) shards.push_back(ReadShardDir(d));
  const ShardDir& first = shards.front();
  std::map<int64_t, const ShardDir*> by_index;
  for (const auto& s : shards) {
    const fs::path file = s.dir / "sweep.json";
    if (s.json["fingerprint"] != first.json["fingerprint"]) {
      Refuse(file, fmt::format("its scenario, --set, --vary, --runs or --seed options differ "
                               "from those of {}: not the same sweep",
                               first.dir.string()));
    }
    if (const std::string key = DifferingKey(s.json, first.json); !key.empty()) {
      Refuse(file, fmt::format("its '{}' differs from that of {}: not the same sweep", key,
                               first.dir.string()));
    }
    if (s.shard.count != first.shard.count) {
      Refuse(file, fmt::format("shard {}/{}: {} is one of {} shards", s.shard.index, s.shard.count,
                               first.dir.string(), first.shard.count));
    }
    by_index.emplace(s.shard.index, &s);
  }
  std::vector<std::pair<int64_t, std::string>> given;
  for (const auto& s : shards) given.emplace_back(s.shard.index, s.dir.string());
  mc::RefuseIncompleteShardSet(given, first.shard.count, out_dir, "sweep");
  std::vector<Axis> axes;
  for (const auto& a : first.json["axes"]) {
    axes.push_back(
        {a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
  }
  const int64_t points = PointCount(axes);

  const fs::path out(out_dir);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out / "sweep.csv", ec))) {
    Refuse(out / "sweep.csv", "a sweep is already here: use another --out, or remove it");
  }
  std::vector<std::string> inputs;
  for (const auto& s : shards) {
    inputs.push_back((s.dir / "sweep.json").string());
    inputs.push_back((s.dir / "sweep.csv").string());
  }
  output::CheckResultDirectory(out_dir, output::ResultKind::kSweep, inputs, false);
  Leftovers leftovers(out);
  if (fs::create_directories(out, ec)) leftovers.CreatedDirectory();
  if (ec) Refuse(out, fmt::format("cannot create the sweep directory: {}", ec.message()));
  const bool had_lock = fs::exists(fs::symlink_status(out / ".rocket6.lock", ec));
  const output::DirectoryLock lock(out_dir, "mc-merge");
  if (!had_lock) leftovers.Made(out / ".rocket6.lock");
  if (!fs::exists(out / output::kMarkerFile)) {
    leftovers.Made(out / output::kMarkerFile);
    config::WriteFileAtomically((out / output::kMarkerFile).string(),
                                output::MarkerText(output::ResultKind::kSweep));
  }
  const fs::path partial = out / fmt::format(".sweep.csv.tmp-{}", ::getpid());
  leftovers.Made(partial);
  WriteMergedTable(by_index, axes, points, partial);
  // The campaigns of a sweep with --runs, each in the shard of its point.
  for (const auto& [index, s] : by_index) {
    if (!fs::is_directory(s->dir / "points")) continue;
    fs::create_directories(out / "points");
    for (const auto& e : fs::directory_iterator(s->dir / "points")) {
      fs::copy(e.path(), out / "points" / e.path().filename(),
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
  }
  nlohmann::json j = first.json;
  j["merged_from"] = nlohmann::json::array();
  for (const auto& [index, s] : by_index) j["merged_from"].push_back(fs::absolute(s->dir).string());
  leftovers.Made(out / "sweep.json");
  config::WriteFileAtomically((out / "sweep.json").string(), j.dump(2) + "\n");
  fs::rename(partial, out / "sweep.csv");
  leftovers.Done();
  return points;
}

int MergeCommand(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                 const std::string& plot_script) {
  std::error_code ec;
  if (shard_dirs.empty() ||
      !fs::exists(fs::symlink_status(fs::path(shard_dirs.front()) / "sweep.json", ec))) {
    return mc::MergeCommand(shard_dirs, out_dir);
  }
  const int64_t points = MergeSweepShards(shard_dirs, out_dir);
  fmt::print("rocket6 mc-merge: {} points of a sweep from {} shards into {}\n", points,
             shard_dirs.size(), out_dir);
  std::fflush(stdout);  // before the plot script's lines
  return output::Plot(out_dir, plot_script);
}

}  // namespace rocket6::sweep
