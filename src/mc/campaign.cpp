#include "mc/campaign.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "config/row_file.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "mc/campaign_statistics.hpp"
#include "mc/progress.hpp"
#include "mc/run_queue.hpp"
#include "mc/shard.hpp"
#include "mc/statistics.hpp"
#include "output/output_place.hpp"
#include "output/plot.hpp"
#include "output/run_output.hpp"
#include "runner/runner.hpp"

namespace rocket6::mc {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void NotThisCampaign(const fs::path& file, const std::string& why) {
  throw core::InputError({file.string(), 0, 0, ""},
                         why +
                             "; it belongs to another campaign (use another --out, or "
                             "remove it to start over)");
}

// Checks the rows of an existing runs.csv (runs range.begin, range.begin + 1, ...), a row at a
// time, and drops a last line cut short by a kill. A row recorded as an error is no result: the
// file is cut before it and it is flown again. Returns how many runs it holds and how many did
// not complete.
std::pair<int64_t, int64_t> AdoptExistingRows(const fs::path& file, const std::string& header,
                                              const CampaignSpec& spec, RunRange range) {
  RunTableReader reader(file.string());
  if (reader.columns().empty()) {
    fs::resize_file(file, 0);  // not even the header made it: start afresh
    return {0, 0};
  }
  const std::string found_header = fmt::format("{}", fmt::join(reader.columns(), ","));
  if (found_header != header) {
    NotThisCampaign(file, fmt::format("its header differs from this campaign's (the scenario's "
                                      "dispersed keys changed?): found '{}', expected '{}'",
                                      found_header, header));
  }
  const std::vector<std::string>& columns = reader.columns();
  const auto status = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "status") -
                                               columns.begin());
  constexpr std::size_t kFirstNumber = 5;  // after run, seed, status, reason, envelope_exceeded
  std::vector<std::string> row;
  int64_t rows = 0, not_completed = 0;
  while (reader.Next(row)) {
    // A blank line is no run (an editor's trailing newlines): said so, at its line, rather
    // than read as one run too many.
    if (reader.line().empty() || reader.line() == "\r") {
      throw core::InputError({file.string(), static_cast<int>(rows) + 2, 0, ""},
                             "a blank line; runs.csv holds only its header and one row per run "
                             "(remove the blank lines, then --resume)");
    }
    if (rows == range.size()) {
      NotThisCampaign(file, fmt::format("it holds more than the {} runs of this campaign{}",
                                        range.size(), spec.shard ? "'s shard" : ""));
    }
    const int64_t k = range.begin + rows;
    const std::string seed = fmt::format("{}", runner::RunSeed(spec.master_seed, k));
    const auto bad_row = [&](const std::string& why) {
      throw core::InputError({file.string(), static_cast<int>(rows) + 2, 0, ""},
                             why +
                                 "; --resume keeps only rows that are results (remove the "
                                 "directory to start over)");
    };
    if (row.size() != columns.size()) {
      bad_row(fmt::format("{} cells, expected {}", row.size(), columns.size()));
    }
    if (row[0] != fmt::format("{}", k) || row[1] != seed) {
      NotThisCampaign(file, fmt::format("line {} is not run {} of master seed {} (seed {})",
                                        rows + 2, k, spec.master_seed, seed));
    }
    // A run recorded as an error (an older rocket6 stored a run it could not write so) is
    // not a result: it is flown again, from here on.
    if (row[status] == output::OutcomeName(output::RunOutcome::kError)) {
      const auto row_start = static_cast<std::uintmax_t>(
          reader.complete_bytes() - static_cast<int64_t>(reader.line().size()) - 1);
      fs::resize_file(file, row_start);
      return {rows, not_completed};
    }
    bool known = false;
    for (const auto o : {output::RunOutcome::kCompleted, output::RunOutcome::kTargetNotReached,
                         output::RunOutcome::kEnvelopeExceeded, output::RunOutcome::kFailed,
                         output::RunOutcome::kInvalidDraw}) {
      known = known || row[status] == output::OutcomeName(o);
    }
    if (!known) bad_row(fmt::format("status '{}' is not a run's outcome", row[status]));
    for (std::size_t c = kFirstNumber; c < row.size(); ++c) {
      if (row[c].empty()) continue;
      double v = 0.0;
      const auto [end, ec] = std::from_chars(row[c].data(), row[c].data() + row[c].size(), v);
      if (ec != std::errc() || end != row[c].data() + row[c].size() || !std::isfinite(v)) {
        bad_row(fmt::format("{} '{}' is not a finite number", columns[c], row[c]));
      }
    }
    not_completed += row[status] != "completed";
    ++rows;
  }
  const auto complete = static_cast<std::uintmax_t>(reader.complete_bytes());
  if (complete < fs::file_size(file)) fs::resize_file(file, complete);
  return {rows, not_completed};
}

nlohmann::json ShardJson(const CampaignSpec& spec) {
  if (!spec.shard) return nullptr;
  const RunRange r = ShardRuns(spec.runs, spec.shard);
  return {{"index", spec.shard->index},
          {"count", spec.shard->count},
          {"first_run", r.begin},
          {"end_run", r.end}};
}

constexpr const char* kResumeWhy =
    "--resume cannot tell whether runs.csv belongs to this campaign (remove the directory to "
    "start over)";

// campaign.json says which campaign runs.csv belongs to: without it (missing, damaged,
// without its seed or fingerprint) --resume cannot tell, and refuses.
void CheckCampaignJson(const fs::path& file, const CampaignSpec& spec,
                       const std::string& fingerprint, const std::vector<DataFileDigest>& digests) {
  const CampaignFile c = ReadCampaignFile(file.string(), kResumeWhy);
  if (c.master_seed != spec.master_seed) {
    NotThisCampaign(file,
                    fmt::format("its master seed is {}, not {}", c.master_seed, spec.master_seed));
  }
  if (c.fingerprint != fingerprint) {
    NotThisCampaign(file, "its scenario (or --set or --step options) differ from this one's");
  }
  if (c.json.value("shard", nlohmann::json()) != ShardJson(spec)) {
    NotThisCampaign(file, "it was flown as another --shard");
  }
  // A campaign written before campaign.json kept the data files' digests resumes on the
  // fingerprint alone (docs/outputs.md says so).
  if (c.data_files) {
    CheckDataFiles(*c.data_files, digests, file.string(),
                   "--resume would mix runs flown with both (use another --out, or remove the "
                   "directory to start over)");
  }
}

// A campaign killed while it made its directory (between mkdir and its marker's rename)
// leaves only the marker's temporary file (..rocket6.tmp-PID) or its lock, or both: names
// rocket6 alone writes, but in a directory not yet marked, which the output-place check would
// read as the user's. Such a directory is the campaign's: its marker is written, the temporary
// removed, and --resume starts it afresh.
void MarkInterruptedStart(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return;
  std::vector<fs::path> temporaries;
  bool only_ours = true, lock = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const std::string tmp = "..rocket6.tmp-";
    const bool marker_tmp = n.rfind(tmp, 0) == 0 && n.size() > tmp.size() &&
                            n.find_first_not_of("0123456789", tmp.size()) == std::string::npos;
    if (marker_tmp && e.is_regular_file(ec)) {
      temporaries.push_back(e.path());
    } else if (n == ".rocket6.lock" && e.is_regular_file(ec)) {
      lock = true;
    } else {
      only_ours = false;
    }
  }
  if (ec || !only_ours || (temporaries.empty() && !lock)) return;
  config::WriteFileAtomically((dir / output::kMarkerFile).string(),
                              output::MarkerText(output::ResultKind::kCampaign));
  for (const auto& t : temporaries) fs::remove(t, ec);
}

nlohmann::json DigestsJson(const std::vector<DataFileDigest>& digests) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& d : digests) a.push_back({{"file", d.file}, {"fnv1a64", d.fnv1a64}});
  return a;
}

nlohmann::json CampaignJson(const CampaignOptions& opt, const std::string& fingerprint,
                            const std::string& scenario_name, int threads,
                            const std::vector<DataFileDigest>& digests) {
  nlohmann::json j;
  j["scenario"] = opt.spec.scenario_file;
  j["scenario_name"] = scenario_name;
  j["scenario_path"] = fs::absolute(opt.spec.scenario_file).lexically_normal().string();
  j["overrides"] = opt.spec.overrides;
  if (!opt.spec.physics.empty()) j["physics"] = opt.spec.physics;
  j["resume_command"] = ResumeCommand(opt);
  j["scenario_fingerprint"] = fingerprint;
  j["data_files"] = DigestsJson(digests);
  j["master_seed"] = opt.spec.master_seed;
  j["runs"] = opt.spec.runs;
  j["threads"] = threads;
  j["trace_runs"] = opt.trace_runs;
  j["run_seed"] = "core::MixSeed(master_seed, run)";
  j["shard"] = ShardJson(opt.spec);
  if (opt.remote != nullptr) j["ranks"] = opt.remote->ranks();
  return j;
}

double ThreadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string TraceFile(const fs::path& dir, int64_t k) {
  return (dir / "traces" / fmt::format("run_{}.csv", k)).string();
}

}  // namespace

std::string ScenarioFingerprint(const scenario::LoadedScenario& nominal,
                                const std::vector<std::string>& overrides) {
  std::string text = scenario::EmitYaml(nominal.effective);
  for (const auto& o : overrides) text += "\n--set " + o;
  return fmt::format("{:016x}", core::Fnv1a64(text));
}

std::vector<DataFileDigest> DataFileDigests(const scenario::ScenarioTemplate& scenario) {
  std::vector<DataFileDigest> out;
  for (const auto& f : scenario.data_files()) {
    const std::optional<std::string> bytes = config::ReadFileBytes(f);
    if (!bytes) {
      throw core::InputError({f, 0, 0, ""},
                             "cannot read this data file of the scenario any more (removed?)");
    }
    out.push_back({f, fmt::format("{:016x}", core::Fnv1a64(*bytes))});
  }
  return out;
}

void CheckDataFiles(const std::vector<DataFileDigest>& recorded,
                    const std::vector<DataFileDigest>& now, const std::string& campaign_json,
                    const std::string& why) {
  std::vector<std::string> before;
  for (const auto& d : recorded) before.push_back(d.fnv1a64);
  std::sort(before.begin(), before.end());
  for (const auto& d : now) {
    const auto it = std::lower_bound(before.begin(), before.end(), d.fnv1a64);
    if (it == before.end() || *it != d.fnv1a64) {
      throw core::InputError(
          {d.file, 0, 0, ""},
          fmt::format("this data file of the scenario changed since the campaign flew (its "
                      "contents are not those {} records): {}",
                      campaign_json, why));
    }
    before.erase(it);
  }
  if (!before.empty()) {
    throw core::InputError(
        {campaign_json, 0, 0, ""},
        fmt::format("the scenario or its data files changed (it reads {} data files, the "
                    "campaign read {}): {}",
                    now.size(), recorded.size(), why));
  }
}

namespace {

// A JSON value as the user would see it in the file, cut short.
std::string Shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

}  // namespace

std::string ScenarioOfCampaign(const nlohmann::json& j, const std::string& campaign_json) {
  const auto named = j["scenario"].get<std::string>();
  if (j.contains("scenario_path") && j["scenario_path"].is_string()) {
    const auto absolute = j["scenario_path"].get<std::string>();
    std::error_code ec;
    if (fs::is_regular_file(absolute, ec)) return absolute;
  }
  std::error_code ec;
  if (!fs::is_regular_file(named, ec)) {
    throw core::InputError({campaign_json, 0, 0, "scenario"},
                           fmt::format("the campaign's scenario '{}' is not found", named));
  }
  return named;
}

CampaignFile ReadCampaignFile(const std::string& file, const std::string& why) {
  const auto bad = [&](const std::string& key, const std::string& what) {
    throw core::InputError({file, 0, 0, key}, what + ": " + why);
  };
  const std::optional<std::string> text = config::ReadFileBytes(file);
  if (!text) bad("", "missing");
  CampaignFile c;
  try {
    c.json = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    bad("", fmt::format("not valid JSON ({})", e.what()));
  }
  const nlohmann::json& j = c.json;
  if (!j.is_object()) bad("", fmt::format("is {}, expected a JSON object", Shown(j)));
  // field(key, where): the member, refused when missing.
  const auto field = [&](const nlohmann::json& in, const char* key,
                         const std::string& path) -> const nlohmann::json& {
    if (!in.contains(key)) bad(path, "missing");
    return in[key];
  };
  const auto whole = [&](const nlohmann::json& in, const char* key, const std::string& path,
                         int64_t lo, int64_t hi) {
    const nlohmann::json& v = field(in, key, path);
    const bool in_range = (v.is_number_unsigned() && v.get<uint64_t>() <= uint64_t(hi) &&
                           int64_t(v.get<uint64_t>()) >= lo) ||
                          (v.is_number_integer() && !v.is_number_unsigned() &&
                           v.get<int64_t>() >= lo && v.get<int64_t>() <= hi);
    if (!in_range) {
      bad(path, fmt::format("is {}, expected a whole number from {} to {}", Shown(v), lo, hi));
    }
    return v.get<int64_t>();
  };
  const auto text_of = [&](const nlohmann::json& in, const char* key, const std::string& path) {
    const nlohmann::json& v = field(in, key, path);
    if (!v.is_string()) bad(path, fmt::format("is {}, expected text", Shown(v)));
    return v.get<std::string>();
  };
  c.scenario = text_of(j, "scenario", "scenario");
  const nlohmann::json& overrides = field(j, "overrides", "overrides");
  if (!overrides.is_array()) {
    bad("overrides", fmt::format("is {}, expected a list of --set options", Shown(overrides)));
  }
  for (const auto& o : overrides) {
    if (!o.is_string()) bad("overrides", fmt::format("holds {}, expected text", Shown(o)));
    c.overrides.push_back(o.get<std::string>());
  }
  if (j.contains("physics")) {
    c.physics = j["physics"].is_string() ? j["physics"].get<std::string>() : std::string("?");
    if (c.physics != "original" && c.physics != "rocket6") {
      bad("physics",
          fmt::format("is {}, expected \"original\" or \"rocket6\"", Shown(j["physics"])));
    }
  }
  const nlohmann::json& seed = field(j, "master_seed", "master_seed");
  if (!seed.is_number_unsigned()) {
    bad("master_seed", fmt::format("is {}, expected a whole number from 0 to {}", Shown(seed),
                                   std::numeric_limits<uint64_t>::max()));
  }
  c.master_seed = seed.get<uint64_t>();
  c.runs = whole(j, "runs", "runs", 1, runner::kMaxCampaignRuns);
  c.fingerprint = text_of(j, "scenario_fingerprint", "scenario_fingerprint");
  c.range = {0, c.runs};
  if (j.contains("shard") && !j["shard"].is_null()) {
    const nlohmann::json& sh = j["shard"];
    if (!sh.is_object()) {
      bad("shard", fmt::format("is {}, expected null or the shard's index, count, first_run and "
                               "end_run",
                               Shown(sh)));
    }
    Shard shard;
    shard.count = whole(sh, "count", "shard.count", 1, c.runs);
    shard.index = whole(sh, "index", "shard.index", 0, shard.count - 1);
    c.shard = shard;
    c.range = ShardRuns(c.runs, c.shard);
    // first_run and end_run follow from the others: a value that does not is damage.
    const int64_t first = whole(sh, "first_run", "shard.first_run", 0, c.runs);
    const int64_t end = whole(sh, "end_run", "shard.end_run", 0, c.runs);
    if (first != c.range.begin) {
      bad("shard.first_run", fmt::format("is {}, expected {} (shard {} of {} of {} runs)", first,
                                         c.range.begin, shard.index, shard.count, c.runs));
    }
    if (end != c.range.end) {
      bad("shard.end_run", fmt::format("is {}, expected {} (shard {} of {} of {} runs)", end,
                                       c.range.end, shard.index, shard.count, c.runs));
    }
  }
  if (j.contains("data_files")) {
    const nlohmann::json& d = j["data_files"];
    if (!d.is_array()) bad("data_files", fmt::format("is {}, expected a list", Shown(d)));
    c.data_files.emplace();
    for (const auto& e : d) {
      if (!e.is_object() || !e.contains("file") || !e["file"].is_string() ||
          !e.contains("fnv1a64") || !e["fnv1a64"].is_string()) {
        bad("data_files",
            fmt::format("holds {}, expected {{\"file\": ..., \"fnv1a64\": ...}}", Shown(e)));
      }
      c.data_files->push_back({e["file"].get<std::string>(), e["fnv1a64"].get<std::string>()});
    }
  }
  return c;
}

std::string ResumeCommand(const CampaignOptions& opt) {
  using output::ShellQuote;
  const CampaignSpec& spec = opt.spec;
  std::string c = fmt::format("{} mc {} --runs {} --seed {} --out {} --traces {}",
                              ShellQuote(opt.program), ShellQuote(spec.scenario_file), spec.runs,
                              spec.master_seed, ShellQuote(opt.out_dir), opt.trace_runs);
  if (spec.physics == "rocket6") c += " --physics rocket6";
  if (spec.shard) c += fmt::format(" --shard {}/{}", spec.shard->index, spec.shard->count);
  for (const auto& o : spec.overrides) c += " --set " + ShellQuote(o);
  return c + " --resume";
}

void RefuseCampaignWithoutResume(const fs::path& dir) {
  const fs::path runs_csv = dir / "runs.csv";
  if (fs::exists(runs_csv)) {
    throw core::InputError({runs_csv.string(), 0, 0, ""},
                           "a campaign is already here: pass --resume to continue it, or use "
                           "another --out");
  }
}

CampaignResult RunCampaign(const CampaignOptions& opt) {
  const CampaignSpec& spec = opt.spec;
  const auto t0 = std::chrono::steady_clock::now();
  // The template was validated with its means when it was loaded: a bad file is a load error
  // with file:line:column, not a campaign of failed runs.
  ROCKET6_CHECK(spec.scenario != nullptr);
  const scenario::LoadedScenario& nominal = spec.scenario->nominal();
  std::vector<std::string> keys;
  for (const auto& d : nominal.dispersed) keys.push_back(d.key);
  const std::string header = RunTableHeader(keys);
  const std::string fingerprint = ScenarioFingerprint(nominal, spec.overrides);
  const std::vector<DataFileDigest> digests = DataFileDigests(*spec.scenario);

  const fs::path dir(opt.out_dir);
  const fs::path runs_csv = dir / "runs.csv";
  if (opt.resume) MarkInterruptedStart(dir);
  // Only a new directory or this kind's own: never a run's, nor one of the user's files.
  output::CheckResultDirectory(dir.string(), output::ResultKind::kCampaign, opt.inputs, false);
  std::error_code mkdir_ec;
  fs::create_directories(dir, mkdir_ec);
  if (mkdir_ec) {
    throw core::InputError(
        {dir.string(), 0, 0, ""},
        fmt::format("cannot create the campaign directory: {}", mkdir_ec.message()));
  }
  // The marker before the lock: a campaign killed between the two leaves a directory that is
  // recognisably a campaign's (a lock file alone would read as a file of the user's).
  if (!fs::exists(dir / output::kMarkerFile)) {
    config::WriteFileAtomically((dir / output::kMarkerFile).string(),
                                output::MarkerText(output::ResultKind::kCampaign));
  }
  const output::DirectoryLock campaign_lock(dir.string(), "mc");
  const RunRange range = ShardRuns(spec.runs, spec.shard);
  int64_t done = 0;
  int64_t failed = 0;  // runs not completed, of those in runs.csv
  // A campaign killed before it recorded any run, by an older rocket6 that wrote runs.csv's
  // header before campaign.json, left runs.csv without rows and no campaign.json: nothing of
  // it is a result, and it starts afresh (this one writes campaign.json first).
  if (opt.resume && fs::exists(runs_csv) && !fs::exists(dir / "campaign.json") &&
      fs::is_regular_file(runs_csv)) {
    RunTableReader reader(runs_csv.string());
    std::vector<std::string> row;
    if (!reader.Next(row)) fs::remove(runs_csv);
  }
  if (fs::exists(runs_csv)) {
    if (!opt.resume) RefuseCampaignWithoutResume(dir);
    CheckCampaignJson(dir / "campaign.json", spec, fingerprint, digests);
    std::tie(done, failed) = AdoptExistingRows(runs_csv, header, spec, range);
  }
  if (opt.interrupt != nullptr) {
    // Interrupted, the campaign leaves its complete rows (each on disk) and no partial trace.
    opt.interrupt->SetReport([dir, runs_csv, runs = range.size(), resume = ResumeCommand(opt)] {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir / "traces", ec)) {
        if (e.path().extension() == ".partial") fs::remove(e.path(), ec);
      }
      int64_t lines = 0;
      std::ifstream in(runs_csv, std::ios::binary);
      for (std::string line; std::getline(in, line) && !in.eof();) ++lines;
      return std::vector<std::string>{
          fmt::format("{} holds {} of {} runs; continue the campaign with: {}", runs_csv.string(),
                      std::max<int64_t>(0, lines - 1), runs, resume)};
    });
  }

  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int64_t pending = range.size() - done;
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(hw);
  threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, pending)));
  nlohmann::json cj = CampaignJson(opt, fingerprint, nominal.scenario.name, threads, digests);
  // campaign.json before runs.csv: whatever instant the campaign is killed at, a runs.csv with
  // rows has the campaign.json that --resume checks them against.
  config::WriteFileAtomically((dir / "campaign.json").string(), cj.dump(2) + "\n");
  config::RowAppender writer(runs_csv.string());
  if (fs::file_size(runs_csv) == 0) writer.Append(header);
  if (opt.trace_runs > 0) fs::create_directories(dir / "traces");
  if (!spec.translation.empty()) {
    config::WriteFileAtomically((dir / "imported_scenario.yaml").string(), spec.translation);
  }
  config::WriteFileAtomically((dir / "scenario_effective.yaml").string(),
                              scenario::EmitYaml(nominal.effective));

  // Workers (these threads, and the remote ones) take runs in order from the queue; finished
  // rows wait there until every earlier row is written, so runs.csv is in run order whatever
  // order the runs finish in. The queue hands out no run more than `window` ahead of the
  // first row not yet written: the rows waiting stay bounded.
  const int64_t slots = threads + (opt.remote != nullptr ? opt.remote->remote_threads() : 0);
  RunQueue queue({range.begin + done, range.end}, std::max<int64_t>(1024, 16 * slots));
  // A run whose outputs could not be written (disk full) is no result: the campaign stops
  // after the rows before it, and --resume flies it again.
  std::mutex error_mu;
  std::exception_ptr write_error;
  const auto worker = [&] {
    for (RunRange r = queue.Take(1); !r.empty(); r = queue.Take(1)) {
      const int64_t k = r.begin;
      const std::string trace = k < opt.trace_runs ? TraceFile(dir, k) : std::string();
      output::RunRecord rec;
      try {
        rec = runner::FlyCampaignRun(*spec.scenario, spec.master_seed, k, trace);
      } catch (const core::OutputError&) {
        {
          std::lock_guard lock(error_mu);
          if (!write_error) write_error = std::current_exception();
        }
        queue.Stop();
        return;
      }
      queue.Deliver(k, RunTableRow(rec, keys), rec.outcome == output::RunOutcome::kCompleted);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads && pending > 0; ++i) pool.emplace_back(worker);

  Progress progress(stderr, ::isatty(STDERR_FILENO) != 0, range.size(), done);
  int64_t written = done;
  const auto on_disk = [&] {
    return fmt::format("{} holds {} of {} runs", runs_csv.string(), written, range.size());
  };
  const auto has_write_error = [&] {
    std::lock_guard lock(error_mu);
    return write_error != nullptr;
  };
  // What the writer (with MPI, the coordinator) costs, for its capacity (bench/mpi_bench.py):
  // its thread's CPU time over the loop, and the wall time of its writes.
  const double cpu0 = ThreadCpuSeconds();
  double write_s = 0.0;
  int64_t writes = 0;
  try {
    // The rows next in order are written together, with one fsync.
    while (written < range.size() && !has_write_error()) {
      const bool busy = opt.remote != nullptr && opt.remote->Poll(queue);
      const auto wait = std::chrono::milliseconds(busy ? 0 : opt.remote != nullptr ? 2 : 200);
      RowBatch batch = queue.TakeReady(wait);
      if (batch.rows > 0) {
        batch.text.pop_back();  // Append adds the last newline
        const auto w0 = std::chrono::steady_clock::now();
        writer.Append(batch.text);
        write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        ++writes;
        written += batch.rows;
        failed += batch.not_completed;
      }
      // Finished runs still waiting for an earlier one count as done in the progress.
      if (opt.show_progress) progress.Update(written + queue.waiting(), failed);
      if (opt.cancel != nullptr && *opt.cancel && written < range.size()) {
        throw runner::Interrupted();
      }
    }
  } catch (const core::OutputError& e) {
    queue.Stop();
    for (auto& t : pool) t.join();
    throw core::OutputError(
        fmt::format("{}; {}: free space and continue with --resume", e.what(), on_disk()));
  } catch (...) {
    queue.Stop();
    for (auto& t : pool) t.join();
    // The runs finished in order are kept, so that the campaign resumes from them.
    for (RowBatch batch = queue.TakeReady(std::chrono::milliseconds(0)); batch.rows > 0;
         batch = queue.TakeReady(std::chrono::milliseconds(0))) {
      batch.text.pop_back();
      writer.Append(batch.text);
      written += batch.rows;
    }
    throw;
  }
  for (auto& t : pool) t.join();
  if (write_error) {
    try {
      // The rows before the run that could not be written are results: they go to disk.
      for (RowBatch batch = queue.TakeReady(std::chrono::milliseconds(0)); batch.rows > 0;
           batch = queue.TakeReady(std::chrono::milliseconds(0))) {
        batch.text.pop_back();
        writer.Append(batch.text);
        written += batch.rows;
        failed += batch.not_completed;
      }
      std::rethrow_exception(write_error);
    } catch (const core::OutputError& e) {
      if (opt.show_progress) progress.Finish(written, failed);
      throw core::OutputError(
          fmt::format("{}; {}: free space and continue with --resume", e.what(), on_disk()));
    }
  }
  if (opt.show_progress) progress.Finish(written, failed);

  // Statistics from the file as written, so a resumed campaign's are those of a straight one.
  CampaignResult result;
  result.runs = range.size();
  result.ran = pending;
  result.threads = static_cast<int>(slots);
  result.statistics = CampaignStatisticsOfFile(runs_csv.string());
  config::WriteFileAtomically((dir / "statistics.json").string(), result.statistics.dump(2) + "\n");
  // A figure drawn before or during this invocation (rocket6 plot of a campaign still flying)
  // shows fewer runs than runs.csv now holds: removed, for the front end to redraw.
  if (pending > 0) {
    for (const char* figure : output::kCampaignFigures) {
      std::error_code ec;
      if (fs::is_regular_file(fs::symlink_status(dir / figure, ec))) {
        result.removed_figures = fs::remove(dir / figure, ec) || result.removed_figures;
      }
    }
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cj["wall_time_s"] = result.wall_time_s;
  cj["peak_rss_kib"] = output::PeakResidentKib();
  cj["ran_in_this_invocation"] = pending;
  cj["writer"] = {{"rows", written - done},
                  {"cpu_s", ThreadCpuSeconds() - cpu0},
                  {"write_s", write_s},
                  {"writes", writes}};
  cj["completed"] = result.statistics["completed"];
  cj["failed"] = result.statistics["failed"];
  config::WriteFileAtomically((dir / "campaign.json").string(), cj.dump(2) + "\n");
  return result;
}

void PrintCampaignSummary(std::FILE* out, const CampaignSpec& spec, const CampaignResult& r,
                          const std::string& out_dir) {
  const auto& st = r.statistics;
  fmt::print(out,
             "rocket6 mc: {} runs of {} (master seed {}), {} flown now on {} threads in {:.1f} s\n",
             r.runs, spec.scenario_file, spec.master_seed, r.ran, r.threads, r.wall_time_s);
  fmt::print(out, "  completed {}, not completed {}:", st["completed"].get<int64_t>(),
             st["failed"].get<int64_t>());
  for (const auto& [status, n] : st["by_status"].items()) {
    fmt::print(out, " {} {}", status, n.get<int64_t>());
  }
  fmt::print(out, "; outside the envelope {}\n", st["envelope_exceeded"]["runs"].get<int64_t>());
  for (const char* name : kCampaignMetrics) {
    const auto& m = st["metrics"][name];
    if (m["mean"].is_null()) continue;
    fmt::print(out, "  {:<28} mean {:>12.6g}  sigma {:>12.6g}  (n = {})\n", name,
               m["mean"].get<double>(), m["sigma"].is_null() ? 0.0 : m["sigma"].get<double>(),
               m["count"].get<int64_t>());
  }
  fmt::print(out, "  outputs: {}/{{runs.csv, statistics.json, campaign.json, traces/}}\n", out_dir);
}

}  // namespace rocket6::mc
