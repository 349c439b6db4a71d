#include "mc/campaign.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "mc/progress.hpp"
#include "mc/statistics.hpp"
#include "output/run_output.hpp"
#include "runner/runner.hpp"

namespace rocket6::mc {
namespace fs = std::filesystem;
namespace {

// The metrics statistics.json summarizes, in this order (those present in runs.csv).
constexpr const char* kMetrics[] = {"beco_time_s", "radius_error_m", "speed_error_mps",
                                    "flight_path_angle_error_deg"};

std::string ReadWholeFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// runs.csv opened for appending; each row is on disk (fsync) before Append returns.
class RowWriter {
 public:
  explicit RowWriter(const fs::path& file) : file_(file.string()) {
    fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("cannot write {}", file_));
  }
  ~RowWriter() {
    if (fd_ >= 0) ::close(fd_);
  }
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;

  void Append(const std::string& line) {
    const std::string text = line + "\n";
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(fmt::format("error writing {}", file_));
      written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd_) != 0) throw std::runtime_error(fmt::format("error syncing {}", file_));
  }

 private:
  std::string file_;
  int fd_ = -1;
};

// Hash of what a campaign flies (the effective mean configuration and the overrides), kept in
// campaign.json so that --resume refuses a scenario changed in between.
std::string ScenarioFingerprint(const scenario::LoadedScenario& nominal, const CampaignSpec& spec) {
  std::string text = scenario::EmitYaml(nominal.effective);
  for (const auto& o : spec.overrides) text += "\n--set " + o;
  return fmt::format("{:016x}", core::Fnv1a64(text));
}

[[noreturn]] void NotThisCampaign(const fs::path& file, const std::string& why) {
  throw core::InputError({file.string(), 0, 0, ""},
                         why +
                             "; it belongs to another campaign (use another --out, or "
                             "remove it to start over)");
}

// Checks the rows of an existing runs.csv and drops a last line cut short by a kill.
// Returns how many runs it holds.
int64_t AdoptExistingRows(const fs::path& file, const std::string& header,
                          const CampaignSpec& spec) {
  const std::string text = ReadWholeFile(file);
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) fs::resize_file(file, complete);
  if (complete == 0) {
    fs::resize_file(file, 0);  // not even the header made it: start afresh
    return 0;
  }
  const RunTable table = ParseRunTable(text.substr(0, complete));
  const std::string found_header = fmt::format("{}", fmt::join(table.columns, ","));
  if (found_header != header) {
    NotThisCampaign(file, fmt::format("its header differs from this campaign's (the scenario's "
                                      "dispersed keys changed?): found '{}', expected '{}'",
                                      found_header, header));
  }
  const auto rows = static_cast<int64_t>(table.rows.size());
  if (rows > spec.runs) {
    NotThisCampaign(file, fmt::format("it holds {} runs, more than --runs {}", rows, spec.runs));
  }
  for (int64_t k = 0; k < rows; ++k) {
    const auto& row = table.rows[static_cast<std::size_t>(k)];
    const std::string seed = fmt::format("{}", runner::RunSeed(spec.master_seed, k));
    if (row.size() != table.columns.size() || row[0] != fmt::format("{}", k) || row[1] != seed) {
      NotThisCampaign(file, fmt::format("line {} is not run {} of master seed {} (seed {})", k + 2,
                                        k, spec.master_seed, seed));
    }
  }
  return rows;
}

void CheckCampaignJson(const fs::path& file, const CampaignSpec& spec,
                       const std::string& fingerprint) {
  if (!fs::exists(file)) return;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadWholeFile(file));
  } catch (const nlohmann::json::exception&) {
    return;  // unreadable: the checks of runs.csv itself still apply
  }
  if (j.value("master_seed", spec.master_seed) != spec.master_seed) {
    NotThisCampaign(file, fmt::format("its master seed is {}, not {}",
                                      j["master_seed"].get<uint64_t>(), spec.master_seed));
  }
  if (j.value("scenario_fingerprint", fingerprint) != fingerprint) {
    NotThisCampaign(file, "its scenario (or --set options) differ from this one's");
  }
}

nlohmann::json CampaignJson(const CampaignOptions& opt, const std::string& fingerprint,
                            const std::string& scenario_name, int threads) {
  nlohmann::json j;
  j["scenario"] = opt.spec.scenario_file;
  j["scenario_name"] = scenario_name;
  j["overrides"] = opt.spec.overrides;
  j["scenario_fingerprint"] = fingerprint;
  j["master_seed"] = opt.spec.master_seed;
  j["runs"] = opt.spec.runs;
  j["threads"] = threads;
  j["trace_runs"] = opt.trace_runs;
  j["run_seed"] = "core::MixSeed(master_seed, run)";
  return j;
}

std::string TraceFile(const fs::path& dir, int64_t k) {
  return (dir / "traces" / fmt::format("run_{}.csv", k)).string();
}

nlohmann::json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json SummaryJson(const SampleSummary& s) {
  return {{"count", s.count},
          {"mean", OrNull(s.mean)},
          {"sigma", OrNull(s.sigma)},
          {"min", OrNull(s.min)},
          {"max", OrNull(s.max)},
          {"p5", OrNull(s.p5)},
          {"p50", OrNull(s.p50)},
          {"p95", OrNull(s.p95)},
          {"mean_ci95", {OrNull(s.mean_ci95_lo), OrNull(s.mean_ci95_hi)}},
          {"sigma_ci95", {OrNull(s.sigma_ci95_lo), OrNull(s.sigma_ci95_hi)}}};
}

}  // namespace

nlohmann::json CampaignStatistics(const RunTable& table) {
  nlohmann::json j;
  const int status = table.Column("status");
  ROCKET6_CHECK(status >= 0);
  // The insertion statistics are over the runs that reached an insertion: completed, and
  // envelope_exceeded (inserted, but outside the envelope: by_status and envelope say how many).
  std::vector<std::size_t> completed;
  int64_t completed_count = 0;
  std::map<std::string, int64_t> by_status;
  const int exceeded = table.Column("envelope_exceeded");
  std::map<std::string, int64_t> by_limit;
  int64_t outside = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const std::string& s = table.rows[i][static_cast<std::size_t>(status)];
    ++by_status[s];
    const bool ok = s == output::OutcomeName(output::RunOutcome::kCompleted);
    completed_count += ok ? 1 : 0;
    if (ok || s == output::OutcomeName(output::RunOutcome::kEnvelopeExceeded)) {
      completed.push_back(i);
    }
    if (exceeded >= 0) {
      const std::string& names = table.rows[i][static_cast<std::size_t>(exceeded)];
      if (!names.empty()) ++outside;
      std::size_t start = 0;
      while (start < names.size()) {
        const std::size_t end = std::min(names.find(';', start), names.size());
        ++by_limit[names.substr(start, end - start)];
        start = end + 1;
      }
    }
  }
  j["runs"] = table.rows.size();
  j["completed"] = completed_count;
  j["failed"] = static_cast<int64_t>(table.rows.size()) - completed_count;
  j["by_status"] = by_status;
  j["insertion_statistics_over"] = {"completed", "envelope_exceeded"};
  // Runs that left the envelope (whatever their status), in all and per limit.
  j["envelope_exceeded"] = {{"runs", outside}, {"by_limit", by_limit}};
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<std::string> names(std::begin(kMetrics), std::end(kMetrics));
  // Navigation errors at insertion, when the runs have them.
  for (const auto& c : table.columns) {
    if (c.rfind("nav_", 0) == 0) names.push_back(c);
  }
  for (const auto& name : names) {
    const int col = table.Column(name);
    if (col < 0) continue;
    std::vector<double> v;
    for (const std::size_t i : completed) {
      if (const auto x = table.Number(i, col)) v.push_back(*x);
    }
    metrics[name] = SummaryJson(Summarize(v));
  }
  j["metrics"] = metrics;

  const int rx = table.Column("radius_error_m"), ry = table.Column("speed_error_mps");
  std::vector<Eigen::Vector2d> points;
  for (const std::size_t i : completed) {
    const auto x = table.Number(i, rx), y = table.Number(i, ry);
    if (x && y) points.emplace_back(*x, *y);
  }
  if (const auto e = FitErrorEllipse(points, 0.5)) {
    int64_t inside = 0;
    for (const auto& p : points) inside += e->Contains(p) ? 1 : 0;
    j["error_ellipse_50"] = {
        {"x", "radius_error_m"},
        {"y", "speed_error_mps"},
        {"probability", e->probability},
        {"scale_sqrt_chi2_2", e->scale},
        {"centre", {e->centre.x(), e->centre.y()}},
        {"covariance",
         {{e->covariance(0, 0), e->covariance(0, 1)}, {e->covariance(1, 0), e->covariance(1, 1)}}},
        {"semi_major", e->semi_major},
        {"semi_minor", e->semi_minor},
        {"orientation_deg", e->orientation_deg},
        {"points", points.size()},
        {"points_inside", inside}};
  } else {
    j["error_ellipse_50"] = nullptr;
  }
  j["method"] = {
      {"sigma", "sample standard deviation, divisor n - 1"},
      {"percentiles", "linear interpolation between closest ranks (Hyndman-Fan type 7)"},
      {"mean_ci95", "mean -+ t(0.975, n-1) sigma / sqrt(n), t from the incomplete beta function"},
      {"sigma_ci95",
       "sigma sqrt((n-1) / chi2(0.975, n-1)) .. sigma sqrt((n-1) / chi2(0.025, n-1))"},
      {"error_ellipse_50",
       "centre the mean; semi-axes sqrt(2 ln 2 lambda_i) of the sample covariance's eigenvalues; "
       "orientation of the major axis from the x axis toward y, in the axes' own units"}};
  return j;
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
  const std::string fingerprint = ScenarioFingerprint(nominal, spec);

  const fs::path dir(opt.out_dir);
  const fs::path runs_csv = dir / "runs.csv";
  fs::create_directories(dir);
  int64_t done = 0;
  if (fs::exists(runs_csv)) {
    if (!opt.resume) {
      throw core::InputError({runs_csv.string(), 0, 0, ""},
                             "a campaign is already here: pass --resume to continue it, or use "
                             "another --out");
    }
    CheckCampaignJson(dir / "campaign.json", spec, fingerprint);
    done = AdoptExistingRows(runs_csv, header, spec);
  }
  RowWriter writer(runs_csv);
  if (fs::file_size(runs_csv) == 0) writer.Append(header);
  if (opt.trace_runs > 0) fs::create_directories(dir / "traces");

  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int64_t pending = spec.runs - done;
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(hw);
  threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, pending)));
  nlohmann::json cj = CampaignJson(opt, fingerprint, nominal.scenario.name, threads);
  config::WriteFileAtomically((dir / "campaign.json").string(), cj.dump(2) + "\n");
  if (!spec.translation.empty()) {
    config::WriteFileAtomically((dir / "imported_scenario.yaml").string(), spec.translation);
  }
  config::WriteFileAtomically((dir / "scenario_effective.yaml").string(),
                              scenario::EmitYaml(nominal.effective));

  // Workers take run indices in turn; finished rows wait in `ready` until every earlier row
  // is written, so runs.csv is in run order whatever order the runs finish in.
  std::mutex mu;
  std::condition_variable cv;
  std::map<int64_t, std::pair<std::string, bool>> ready;  // index -> (row, completed)
  std::atomic<int64_t> next{done};
  std::atomic<bool> stop{false};
  int64_t failed = 0;
  {
    // Failed runs already in runs.csv count in the progress line too.
    const RunTable before = ParseRunTable(ReadWholeFile(runs_csv));
    const int status = before.Column("status");
    for (const auto& row : before.rows)
      failed += row[static_cast<std::size_t>(status)] != "completed";
  }
  const auto worker = [&] {
    while (!stop) {
      const int64_t k = next.fetch_add(1);
      if (k >= spec.runs) return;
      const std::string trace = k < opt.trace_runs ? TraceFile(dir, k) : std::string();
      const output::RunRecord r =
          runner::FlyCampaignRun(*spec.scenario, spec.master_seed, k, trace);
      std::string row = RunTableRow(r, keys);
      {
        std::lock_guard lock(mu);
        ready.emplace(k,
                      std::make_pair(std::move(row), r.outcome == output::RunOutcome::kCompleted));
      }
      cv.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads && pending > 0; ++i) pool.emplace_back(worker);

  Progress progress(stderr, ::isatty(STDERR_FILENO) != 0, spec.runs, done);
  int64_t written = done;
  try {
    std::unique_lock lock(mu);
    while (written < spec.runs) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      while (!ready.empty() && ready.begin()->first == written) {
        auto node = ready.extract(ready.begin());
        lock.unlock();
        writer.Append(node.mapped().first);
        lock.lock();
        failed += node.mapped().second ? 0 : 1;
        ++written;
      }
      // Finished runs still waiting for an earlier one count as done in the progress.
      if (opt.show_progress) progress.Update(written + static_cast<int64_t>(ready.size()), failed);
      if (opt.cancel != nullptr && *opt.cancel && written < spec.runs) throw runner::Interrupted();
    }
  } catch (...) {
    stop = true;
    for (auto& t : pool) t.join();
    // The runs finished in order are kept, so that the campaign resumes from them.
    for (; !ready.empty() && ready.begin()->first == written; ++written) {
      writer.Append(ready.begin()->second.first);
      ready.erase(ready.begin());
    }
    throw;
  }
  for (auto& t : pool) t.join();
  if (opt.show_progress) progress.Finish(written, failed);

  // Statistics from the file as written, so a resumed campaign's are those of a straight one.
  CampaignResult result;
  result.runs = spec.runs;
  result.ran = pending;
  result.threads = threads;
  result.statistics = CampaignStatistics(ParseRunTable(ReadWholeFile(runs_csv)));
  config::WriteFileAtomically((dir / "statistics.json").string(), result.statistics.dump(2) + "\n");
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cj["wall_time_s"] = result.wall_time_s;
  cj["peak_rss_kib"] = output::PeakResidentKib();
  cj["ran_in_this_invocation"] = pending;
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
  for (const char* name : kMetrics) {
    const auto& m = st["metrics"][name];
    if (m["mean"].is_null()) continue;
    fmt::print(out, "  {:<28} mean {:>12.6g}  sigma {:>12.6g}  (n = {})\n", name,
               m["mean"].get<double>(), m["sigma"].is_null() ? 0.0 : m["sigma"].get<double>(),
               m["count"].get<int64_t>());
  }
  fmt::print(out, "  outputs: {}/{{runs.csv, statistics.json, campaign.json, traces/}}\n", out_dir);
}

}  // namespace rocket6::mc
