#include "sweep/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>

#include "config/row_file.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "mc/campaign.hpp"
#include "mc/commands.hpp"
#include "mc/progress.hpp"
#include "mc/run_table.hpp"
#include "mc/statistics.hpp"
#include "output/fields.hpp"
#include "output/output_place.hpp"
#include "output/plot.hpp"
#include "runner/commands.hpp"

namespace rocket6::sweep {
namespace fs = std::filesystem;
namespace {

constexpr int64_t kMaxCount = 100000;    ///< values of one axis
constexpr int64_t kMaxPoints = 1000000;  ///< 10^6: the grid's points

[[noreturn]] void BadVary(const std::string& option, const std::string& why) {
  throw core::InputError({"--vary " + option, 0, 0, ""}, why);
}

double Number(const std::string& option, const std::string& text, const char* what) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    BadVary(option, fmt::format("{} '{}' is not a finite number", what, text));
  }
  return v;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

runner::Source PointSource(const SweepSpec& spec, const std::vector<std::size_t>& point) {
  runner::Source s = spec.source;
  const std::vector<std::string> own = PointOverrides(spec.axes, point);
  s.overrides.insert(s.overrides.end(), own.begin(), own.end());
  return s;
}

// The point's first cells: its index and its values.
std::string PointCells(const std::vector<Axis>& axes, int64_t k,
                       const std::vector<std::size_t>& point) {
  std::vector<std::string> cells = {fmt::format("{}", k)};
  for (std::size_t a = 0; a < axes.size(); ++a) cells.push_back(axes[a].values[point[a]]);
  return fmt::format("{}", fmt::join(cells, ","));
}

// A runs.csv row without its run and seed cells (the first two, which hold no comma).
std::string ResultCells(const output::RunRecord& r) {
  const std::string row = mc::RunTableRow(r, {});
  return row.substr(row.find(',', row.find(',') + 1) + 1);
}

std::string CapabilityRow(const SweepSpec& spec, int64_t k, const std::vector<std::size_t>& point,
                          const std::atomic<bool>* cancel);

// The single run of a point: the dispersed values at their means. A failure to load or fly
// is the point's outcome (error), as in a campaign; an interruption is not.
std::string FlyPoint(const SweepSpec& spec, int64_t k, const std::vector<std::size_t>& point,
                     const std::atomic<bool>* cancel) {
  if (spec.payload) return CapabilityRow(spec, k, point, cancel);
  output::RunRecord r;
  r.index = k;
  try {
    const runner::Loaded loaded = runner::Load(PointSource(spec, point));
    r = runner::Fly(loaded.vehicles[0].scenario.Sample(std::nullopt), nullptr, cancel).record;
  } catch (const runner::Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    r.outcome = output::RunOutcome::kError;
    r.reason = e.what();
  }
  return PointCells(spec.axes, k, point) + "," + ResultCells(r);
}

std::string Format(const std::optional<double>& v) {
  return v ? fmt::format("{}", *v) : std::string();
}

// A capability point: the heaviest payload that reaches the target there.
std::string CapabilityRow(const SweepSpec& spec, int64_t k, const std::vector<std::size_t>& point,
                          const std::atomic<bool>* cancel) {
  trade::PayloadSearchSpec ps = *spec.payload;
  ps.source = PointSource(spec, point);
  const trade::PayloadSearchResult r =
      trade::SearchMaximumPayload(ps, [&](double m) { return trade::FlyTrial(ps, m, cancel); });
  const trade::PayloadTrial& at = r.best ? *r.best : r.trials.front();
  const auto& in = at.record.insertion;
  const auto& env = at.record.envelope;
  const auto num = [](std::optional<double> v) { return Format(v); };
  std::vector<std::string> cells = {
      PointCells(spec.axes, k, point),
      r.payload_kg ? trade::PayloadText(*r.payload_kg) : std::string(),
      r.at_max ? "1" : "0",
      fmt::format("{}", r.trials.size()),
      output::OutcomeName(at.record.outcome),
      mc::CleanCell(r.payload_kg ? std::string() : at.why),
      num(in ? std::optional(in->fuel_remaining_kg) : std::nullopt),
      num(in ? std::optional(in->radius_error_m) : std::nullopt),
      num(in ? std::optional(in->speed_error_mps) : std::nullopt),
      num(in ? std::optional(in->flight_path_angle_error_deg) : std::nullopt),
      num(at.kick_pitch_deg),
      num(env ? std::optional(env->alpha_total_high_qbar_deg.value) : std::nullopt),
      num(env ? std::optional(env->qbar_alpha_kpadeg.value) : std::nullopt),
      r.check ? trade::PayloadText(r.check->payload_kg) : std::string(),
      r.check ? std::string(output::OutcomeName(r.check->record.outcome)) : std::string()};
  return fmt::format("{}", fmt::join(cells, ","));
}

// A campaign point's row from its runs.csv.
std::string CampaignRow(const SweepSpec& spec, int64_t k, const std::vector<std::size_t>& point,
                        const mc::RunTable& t) {
  const int status = t.Column("status"), exceeded = t.Column("envelope_exceeded");
  const std::string completed = output::OutcomeName(output::RunOutcome::kCompleted);
  const std::string outside = output::OutcomeName(output::RunOutcome::kEnvelopeExceeded);
  int64_t n_completed = 0, n_outside = 0;
  std::vector<bool> inserted;
  for (const auto& row : t.rows) {
    const std::string& s = row[static_cast<std::size_t>(status)];
    n_completed += s == completed ? 1 : 0;
    n_outside += row[static_cast<std::size_t>(exceeded)].empty() ? 0 : 1;
    inserted.push_back(s == completed || s == outside);
  }
  std::vector<std::string> cells = {
      PointCells(spec.axes, k, point), fmt::format("{}", t.rows.size()),
      fmt::format("{}", n_completed),
      fmt::format("{}", static_cast<int64_t>(t.rows.size()) - n_completed),
      fmt::format("{}", n_outside)};
  for (const auto& f : output::kResultFields) {
    if (f.runs_column == nullptr) continue;
    // A number of the insertion (it has a summary.json key) over the runs that reached one.
    const bool of_insertion = f.summary_key != nullptr;
    const int col = t.Column(f.runs_column);
    std::vector<double> v;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (of_insertion && !inserted[i]) continue;
      if (const auto x = t.Number(i, col)) v.push_back(*x);
    }
    const mc::SampleSummary s = mc::Summarize(v);
    cells.push_back(Format(s.mean));
    cells.push_back(Format(s.sigma));
  }
  return fmt::format("{}", fmt::join(cells, ","));
}

std::string Fingerprint(const runner::Loaded& base, const SweepSpec& spec, uint64_t master_seed) {
  std::string text = scenario::EmitYaml(base.vehicles[0].scenario.nominal().effective);
  for (const auto& o : spec.source.overrides) text += "\n--set " + o;
  for (const auto& a : spec.axes)
    text += fmt::format("\n--vary {}={}", a.key, fmt::join(a.values, ","));
  text += fmt::format("\n--runs {} --seed {}", spec.runs, master_seed);
  if (spec.payload) {
    text += fmt::format("\n--max-payload --reserve {} --precision {} --payload-bound {}",
                        spec.payload->reserve_kg, spec.payload->precision_kg, spec.payload->max_kg);
  }
  return fmt::format("{:016x}", core::Fnv1a64(text));
}

[[noreturn]] void NotThisSweep(const fs::path& file, int64_t line, const std::string& why) {
  throw core::InputError({file.string(), static_cast<int>(line), 0, ""},
                         why +
                             ": it is another sweep's, or damaged, and is left as it is (use "
                             "another --out, or remove it to start over)");
}

// Whether `text` could be the start of `expected` cut short by a kill (a prefix of it), or
// the whole of it and more (`expected` is a row's first cells).
bool IsPrefixOf(const std::string& text, const std::string& expected) {
  return expected.compare(0, text.size(), text) == 0 && text.size() <= expected.size();
}

// Where a header read back differs from this sweep's, in a few words: the first column that
// differs (the whole header of a sweep runs to hundreds of characters).
std::string HeaderDifference(const std::string& line, const std::string& header, bool complete) {
  const std::vector<std::string> found = mc::SplitCsvLine(line);
  const std::vector<std::string> expected = mc::SplitCsvLine(header);
  std::size_t c = 0;
  while (c < found.size() && c < expected.size() && found[c] == expected[c]) ++c;
  const auto cell = [](const std::vector<std::string>& v, std::size_t i) {
    return i < v.size() ? "'" + v[i].substr(0, 80) + "'" : std::string("nothing");
  };
  return fmt::format("its header differs from this sweep's at column {}: found {}, expected {}{}",
                     c + 1, cell(found, c), cell(expected, c),
                     complete ? "" : " (and the line has no newline)");
}

struct ExistingRows {
  int64_t rows = 0;                   ///< complete rows of this sweep's points, 0, 1, ...
  std::uintmax_t complete_bytes = 0;  ///< where a last line cut short by a kill starts
};

// Checks every line of an existing sweep.csv, reading it a line at a time (a 10^6-point table
// is not loaded whole), and changes nothing: the header, each row the point of its line with
// the point's values and the header's number of cells, no more rows than points. A last line
// without its newline (a kill while it was written) is accepted only when it is the start of
// the line that belongs there; the caller cuts it off once every check has passed.
ExistingRows CheckExistingRows(const fs::path& file, const std::string& header,
                               const SweepSpec& spec, const std::optional<mc::Shard>& shard) {
  const int64_t total = ShardPointCount(PointCount(spec.axes), shard);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (!fs::is_regular_file(st)) {
    throw core::InputError({file.string(), 0, 0, ""},
                           "is not a regular file: refusing to read or replace it (use another "
                           "--out)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::InputError({file.string(), 0, 0, ""}, "cannot be read");
  const std::size_t columns = mc::SplitCsvLine(header).size();
  ExistingRows r;
  std::string line;
  for (int64_t n = 1; std::getline(in, line); ++n) {
    const bool complete = !in.eof();
    if (n == 1) {
      if (complete ? line != header : !IsPrefixOf(line, header)) {
        NotThisSweep(file, n, HeaderDifference(line, header, complete));
      }
    } else {
      if (n - 2 >= total) {
        NotThisSweep(file, n, fmt::format("more rows than this sweep's {} points", total));
      }
      const int64_t k = ShardPoint(n - 2, shard);
      const std::string first = PointPrefix(spec.axes, k);
      const bool is_point = complete ? line.rfind(first, 0) == 0
                                     : IsPrefixOf(line, first) || line.rfind(first, 0) == 0;
      if (!is_point) {
        NotThisSweep(file, n,
                     fmt::format("expected point {} ('{}...'), found '{}'", k, first,
                                 line.substr(0, std::min<std::size_t>(line.size(), 80))));
      }
      if (complete && mc::SplitCsvLine(line).size() != columns) {
        NotThisSweep(file, n,
                     fmt::format("point {} has {} cells, the header {}", k,
                                 mc::SplitCsvLine(line).size(), columns));
      }
    }
    if (!complete) break;  // the cut-off last line: neither a row nor part of the kept bytes
    r.complete_bytes += line.size() + 1;
    if (n >= 2) ++r.rows;
  }
  return r;
}

std::string ShardText(const nlohmann::json& shard) {
  if (!shard.is_object()) return shard.dump();
  return fmt::format("{}/{}", shard.value("index", nlohmann::json()).dump(),
                     shard.value("count", nlohmann::json()).dump());
}

// sweep.json is rocket6's when it is a JSON object with this sweep's fingerprint. In a
// directory without the marker (written before markers existed) it is the only sign that the
// file is not the user's, so anything else is refused; in a marked directory too, as the file
// is written whole (WriteFileAtomically) and so is never damaged by a kill.
void CheckSweepJson(const fs::path& file, const std::string& fingerprint,
                    const nlohmann::json& shard) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(config::ReadWholeFile(file.string()));
  } catch (const nlohmann::json::exception&) {
    j = nullptr;
  }
  if (!j.is_object() || !j.contains("fingerprint") || !j["fingerprint"].is_string()) {
    throw core::InputError({file.string(), 0, 0, ""},
                           "is not a sweep's sweep.json (no fingerprint): rocket6 did not write "
                           "it; refusing to replace it (use another --out)");
  }
  if (j["fingerprint"].get<std::string>() != fingerprint) {
    NotThisSweep(file, 0,
                 "its scenario, --set, --vary, --runs or --seed options differ from this one's");
  }
  if (j.value("shard", nlohmann::json()) != shard) {
    NotThisSweep(file, 0,
                 fmt::format("it was flown as {}, this sweep is {}",
                             j.contains("shard") ? "shard " + ShardText(j["shard"]) : "no shard",
                             shard.is_null() ? "no shard" : "shard " + ShardText(shard)));
  }
}

// The first point, then each value of each axis once (the other axes at their first values),
// loaded before anything is written: a value the scenario refuses is an error naming its key
// at the cost of one load per value, not one per point (1000 x 1000 points: 2000 loads). The
// loads share `threads`; the error reported is the first value's in axis order, whatever order
// the threads meet them in. A combination of values that only fails together is found when
// its point flies (its row's status is error, with the reason).
void CheckValues(const SweepSpec& spec, int threads) {
  std::vector<std::vector<std::size_t>> checks = {std::vector<std::size_t>(spec.axes.size(), 0)};
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    for (std::size_t i = 1; i < spec.axes[a].values.size(); ++i) {
      checks.push_back(checks.front());
      checks.back()[a] = i;
    }
  }
  const auto n = static_cast<int64_t>(checks.size());
  std::atomic<int64_t> next{0};
  std::atomic<int64_t> first_bad{n};
  std::mutex mu;
  std::map<int64_t, std::exception_ptr> errors;
  const auto worker = [&] {
    for (int64_t k = next.fetch_add(1); k < n && k < first_bad; k = next.fetch_add(1)) {
      try {
        runner::Load(PointSource(spec, checks[static_cast<std::size_t>(k)]));
      } catch (...) {
        const std::lock_guard lock(mu);
        errors.emplace(k, std::current_exception());
        if (k < first_bad) first_bad = k;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int64_t t = 1; t < std::min<int64_t>(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (!errors.empty()) std::rethrow_exception(errors.begin()->second);
}

}  // namespace

Axis ParseAxis(const std::string& option) {
  const std::size_t eq = option.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == option.size()) {
    BadVary(option, "expected KEY=START:STOP:COUNT or KEY=V1,V2,...");
  }
  Axis a;
  a.key = option.substr(0, eq);
  const std::string values = option.substr(eq + 1);
  const std::vector<std::string> range = Split(values, ':');
  if (values.find(',') == std::string::npos && range.size() == 3) {
    const double start = Number(option, range[0], "START");
    const double stop = Number(option, range[1], "STOP");
    int64_t count = 0;
    const char* end = range[2].data() + range[2].size();
    const auto [ptr, ec] = std::from_chars(range[2].data(), end, count);
    // COUNT 1 would be START or STOP alone, silently dropping the other end: a range holds
    // both (one value is written as KEY=V).
    if (range[2].empty() || ec != std::errc() || ptr != end || count < 2 || count > kMaxCount) {
      BadVary(option, fmt::format("COUNT '{}' is not a whole number in [2, {}] (a range holds "
                                  "both START and STOP; one value is KEY=V)",
                                  range[2], kMaxCount));
    }
    for (int64_t i = 0; i < count; ++i) {
      // Both ends exactly as written; the values between evenly spaced.
      const double v = i == count - 1 ? stop
                                      : start + (stop - start) * static_cast<double>(i) /
                                                    static_cast<double>(count - 1);
      a.values.push_back(fmt::format("{}", v));
    }
    return a;
  }
  for (const std::string& v : Split(values, ',')) {
    if (v.empty()) BadVary(option, "an empty value in the list V1,V2,...");
    if (v.find_first_of("\"\n\r") != std::string::npos) {
      BadVary(option, fmt::format("the value '{}' holds a quote or a line break", v));
    }
    // A list is split at every comma, so a vector or mapping value would arrive in pieces
    // ("[0", "1", "2]") and each fail as YAML: said here, with the way that works.
    if (v.find_first_of("[]{}") != std::string::npos) {
      BadVary(option, fmt::format("the value '{}' holds a bracket: a list V1,V2,... is split at "
                                  "every comma, so a vector or mapping cannot be one of its "
                                  "values; vary its entries one by one (KEY[0]=..., KEY.name=...)",
                                  v));
    }
    a.values.push_back(v);
  }
  return a;
}

std::vector<std::size_t> PointAt(const std::vector<Axis>& axes, int64_t k) {
  std::vector<std::size_t> point(axes.size(), 0);
  auto rest = static_cast<std::size_t>(k);
  for (std::size_t a = axes.size(); a-- > 0;) {
    const std::size_t n = axes[a].values.size();
    point[a] = rest % n;
    rest /= n;
  }
  return point;
}

int64_t PointCount(const std::vector<Axis>& axes) {
  double grid = 1.0;
  for (const Axis& a : axes) grid *= static_cast<double>(a.values.size());
  if (axes.empty() || grid > static_cast<double>(kMaxPoints)) {
    throw core::InputError(
        {"--vary", 0, 0, ""},
        axes.empty() ? std::string("a sweep needs at least one --vary")
                     : fmt::format("the grid has {} points, more than the {} (10^6) a sweep "
                                   "flies: split it into several sweeps (--set the other keys)",
                                   grid, kMaxPoints));
  }
  return static_cast<int64_t>(grid);
}

std::vector<std::vector<std::size_t>> GridPoints(const std::vector<Axis>& axes) {
  std::vector<std::vector<std::size_t>> points;
  const int64_t n = PointCount(axes);
  for (int64_t k = 0; k < n; ++k) points.push_back(PointAt(axes, k));
  return points;
}

std::vector<std::string> PointOverrides(const std::vector<Axis>& axes,
                                        const std::vector<std::size_t>& point) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    out.push_back(axes[a].key + "=" + axes[a].values.at(point.at(a)));
  }
  return out;
}

std::string PointRow(const SweepSpec& spec, int64_t k, const std::atomic<bool>* cancel) {
  return FlyPoint(spec, k, PointAt(spec.axes, k), cancel);
}

std::string PointPrefix(const std::vector<Axis>& axes, int64_t k) {
  return PointCells(axes, k, PointAt(axes, k)) + ",";
}

int64_t ShardPointCount(int64_t points, const std::optional<mc::Shard>& shard) {
  if (!shard) return points;
  return points <= shard->index ? 0 : (points - shard->index + shard->count - 1) / shard->count;
}

int64_t ShardPoint(int64_t j, const std::optional<mc::Shard>& shard) {
  return shard ? shard->index + j * shard->count : j;
}

const std::vector<std::string>& CapabilityColumns() {
  static const std::vector<std::string> kColumns = {"payload_kg",
                                                    "at_max",
                                                    "trials",
                                                    "status",
                                                    "why",
                                                    "fuel_left_kg",
                                                    "radius_error_m",
                                                    "speed_error_mps",
                                                    "flight_path_angle_error_deg",
                                                    "designed_kick_pitch_deg",
                                                    "max_alpha_total_high_qbar_deg",
                                                    "max_qbar_alpha_kpa_deg",
                                                    "check_payload_kg",
                                                    "check_status"};
  return kColumns;
}

std::vector<std::string> SweepColumns(const SweepSpec& spec) {
  std::vector<std::string> c = {"point"};
  for (const Axis& a : spec.axes) c.push_back(a.key);
  if (spec.payload) {
    c.insert(c.end(), CapabilityColumns().begin(), CapabilityColumns().end());
    return c;
  }
  if (spec.runs == 0) {
    const std::vector<std::string> runs = mc::RunTableColumns({});
    c.insert(c.end(), runs.begin() + 2, runs.end());  // without run and seed
    return c;
  }
  c.insert(c.end(), {"runs", "completed", "not_completed", "outside_envelope"});
  for (const auto& f : output::kResultFields) {
    if (f.runs_column == nullptr) continue;
    c.push_back(fmt::format("{}_mean", f.runs_column));
    c.push_back(fmt::format("{}_sigma", f.runs_column));
  }
  return c;
}

SweepResult RunSweep(const SweepOptions& opt) {
  const SweepSpec& spec = opt.spec;
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t points = PointCount(spec.axes);
  if (opt.shard && opt.shard->count > points) {
    throw core::InputError(
        {"--shard", 0, 0, ""},
        fmt::format("{} shards of {} points: at most one shard a point", opt.shard->count, points));
  }
  if (opt.remote != nullptr && spec.runs > 0) {
    throw core::InputError({"--runs", 0, 0, ""},
                           "rocket6-mpi sweep flies single-run points and capability maps: a "
                           "sweep of campaigns is flown by 'rocket6 sweep', or in shards");
  }
  // The rows of this sweep's table: every point, or the shard's (row j is point_of(j)).
  const int64_t total = ShardPointCount(points, opt.shard);
  const auto point_of = [&](int64_t j) { return ShardPoint(j, opt.shard); };
  nlohmann::json shard_json;
  if (opt.shard) shard_json = {{"index", opt.shard->index}, {"count", opt.shard->count}};
  std::set<std::string> keys;
  for (const Axis& a : spec.axes) {
    if (!keys.insert(a.key).second) {
      throw core::InputError({"--vary " + a.key, 0, 0, ""}, "the key is varied twice");
    }
  }
  const runner::Loaded base = runner::Load(spec.source);
  if (base.is_deck) {
    throw core::InputError({spec.source.file, 0, 0, ""},
                           "a sweep flies a YAML scenario: translate the deck first ('rocket6 "
                           "import-cadac')");
  }
  const uint64_t master_seed = spec.master_seed.value_or(base.master_seed);
  const fs::path dir(opt.out_dir);
  const fs::path table = dir / "sweep.csv";
  // Only a new directory or a sweep's own: never a run's or a campaign's, nor one holding the
  // user's files or the scenario, nor one whose files are links out of it.
  output::CheckResultDirectory(dir.string(), output::ResultKind::kSweep, base.inputs, false);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = opt.threads > 0 ? opt.threads : static_cast<int>(hw);
  CheckValues(spec, threads);

  const std::string header = fmt::format("{}", fmt::join(SweepColumns(spec), ","));
  const std::string fingerprint = Fingerprint(base, spec, master_seed);
  std::error_code ec;
  const bool marked = fs::is_regular_file(fs::symlink_status(dir / output::kMarkerFile, ec));
  // What is there is checked before the lock is taken, so that a refused directory of the
  // user's is left without even a lock file; and again under the lock, as another sweep may
  // have written rows in between. Nothing is changed until both have passed.
  const auto check_existing = [&]() -> std::optional<ExistingRows> {
    if (fs::exists(fs::symlink_status(table, ec))) {
      if (!opt.resume) {
        throw core::InputError({table.string(), 0, 0, ""},
                               "a sweep is already here: pass --resume to continue it, or use "
                               "another --out");
      }
      CheckSweepJson(dir / "sweep.json", fingerprint, shard_json);
      return CheckExistingRows(table, header, spec, opt.shard);
    }
    if (!marked && fs::exists(fs::symlink_status(dir / "sweep.json", ec))) {
      // A sweep writes sweep.csv before sweep.json: this one is not a sweep's.
      throw core::InputError({(dir / "sweep.json").string(), 0, 0, ""},
                             "rocket6 did not write it (no sweep.csv beside it, no .rocket6 "
                             "marker): refusing to replace it (use another --out)");
    }
    return std::nullopt;
  };
  check_existing();
  fs::create_directories(dir, ec);
  if (ec) {
    throw core::InputError({dir.string(), 0, 0, ""},
                           fmt::format("cannot create the sweep directory: {}", ec.message()));
  }
  const output::DirectoryLock lock(dir.string(), "sweep");
  const std::optional<ExistingRows> existing = check_existing();
  int64_t done = 0;
  if (existing) {
    done = existing->rows;
    if (existing->complete_bytes < fs::file_size(table)) {
      fs::resize_file(table, existing->complete_bytes);  // the line cut short by a kill
    }
  }
  if (!marked) {
    config::WriteFileAtomically((dir / output::kMarkerFile).string(),
                                output::MarkerText(output::ResultKind::kSweep));
  }
  config::RowAppender writer(table.string());
  if (fs::file_size(table) == 0) writer.Append(header);

  const int64_t pending = total - done;
  nlohmann::json j;
  j["scenario"] = spec.source.file;
  // `sweep --resume DIR` from anywhere: the scenario as given, and where it is.
  j["scenario_path"] = fs::absolute(spec.source.file).lexically_normal().string();
  j["overrides"] = spec.source.overrides;
  j["axes"] = nlohmann::json::array();
  for (const Axis& a : spec.axes) j["axes"].push_back({{"key", a.key}, {"values", a.values}});
  j["points"] = points;
  j["runs_per_point"] = spec.runs;
  if (spec.payload) {
    j["max_payload"] = {{"reserve_kg", spec.payload->reserve_kg},
                        {"precision_kg", spec.payload->precision_kg},
                        {"max_kg", spec.payload->max_kg}};
  }
  j["master_seed"] = master_seed;  // in the fingerprint even without campaigns
  j["fingerprint"] = fingerprint;
  // How it was flown (the rest is what, the same in every way of flying it).
  j["threads"] = threads;
  if (opt.remote != nullptr) j["ranks"] = opt.remote->ranks();
  if (opt.shard) j["shard"] = shard_json;
  config::WriteFileAtomically((dir / "sweep.json").string(), j.dump(2) + "\n");

  mc::Progress progress(stderr, ::isatty(STDERR_FILENO) != 0, total, done, "rocket6 sweep",
                        "points");
  int64_t written = done;
  if (spec.runs > 0) {
    // A campaign per point, one after the other; each flies its runs on the threads.
    for (; written < total; ++written) {
      const int64_t k = point_of(written);
      const std::vector<std::size_t> p = PointAt(spec.axes, k);
      const runner::Loaded loaded = runner::Load(PointSource(spec, p));
      const fs::path point_dir = dir / "points" / fmt::format("point_{}", k);
      mc::CampaignRequest request;
      request.scenario = spec.source.file;
      request.overrides = PointSource(spec, p).overrides;
      request.runs = spec.runs;
      request.seed = master_seed;
      request.out_dir = point_dir.string();
      request.threads = threads;
      request.resume = fs::exists(point_dir / "runs.csv");
      request.traces = 0;
      request.quiet = true;
      mc::CampaignOptions c = mc::CampaignOptionsOf(request, loaded);
      c.cancel = opt.cancel;
      mc::RunCampaign(c);
      writer.Append(CampaignRow(
          spec, k, p, mc::ParseRunTable(config::ReadWholeFile((point_dir / "runs.csv").string()))));
      if (opt.show_progress) progress.Update(written + 1, 0);
    }
  } else {
    // Single runs on a pool of threads (and remote ranks); finished rows wait in `ready`
    // (by row) until every earlier one is written, so that sweep.csv is in point order
    // whatever order they finish in.
    std::mutex mu;
    std::condition_variable cv;
    std::map<int64_t, std::string> ready;
    std::atomic<int64_t> next{done};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    const auto worker = [&] {
      while (!stop) {
        const int64_t k = next.fetch_add(1);
        if (k >= total) return;
        std::string row;
        try {
          row = PointRow(spec, point_of(k), opt.cancel);
        } catch (...) {
          std::lock_guard lock(mu);
          if (!failure) failure = std::current_exception();
          stop = true;
          cv.notify_one();
          return;
        }
        {
          std::lock_guard lock(mu);
          ready.emplace(k, std::move(row));
        }
        cv.notify_one();
      }
    };
    std::vector<std::thread> pool;
    const int64_t n_threads = std::max<int64_t>(1, std::min<int64_t>(threads, pending));
    for (int64_t i = 0; i < n_threads && pending > 0; ++i) pool.emplace_back(worker);
    // The remote ranks take points from the same counter as the threads.
    const auto take = [&]() -> std::optional<int64_t> {
      if (stop) return std::nullopt;
      const int64_t k = next.fetch_add(1);
      return k < total ? std::optional(point_of(k)) : std::nullopt;
    };
    const auto wait = std::chrono::milliseconds(opt.remote != nullptr ? 2 : 200);
    try {
      std::unique_lock lock(mu);
      while (written < total) {
        cv.wait_for(lock, wait);
        if (opt.remote != nullptr) {
          lock.unlock();
          auto rows = opt.remote->Poll(take);
          lock.lock();
          for (auto& [k, row] : rows) {
            ready.emplace(opt.shard ? (k - opt.shard->index) / opt.shard->count : k,
                          std::move(row));
          }
        }
        while (!ready.empty() && ready.begin()->first == written) {
          auto node = ready.extract(ready.begin());
          lock.unlock();
          writer.Append(node.mapped());
          lock.lock();
          ++written;
        }
        if (opt.show_progress) progress.Update(written + static_cast<int64_t>(ready.size()), 0);
        if (failure) std::rethrow_exception(failure);
        if (opt.cancel != nullptr && *opt.cancel && written < total) throw runner::Interrupted();
      }
    } catch (...) {
      stop = true;
      for (auto& t : pool) t.join();
      // The points finished in order are kept, so that the sweep resumes from them.
      for (; !ready.empty() && ready.begin()->first == written; ++written) {
        writer.Append(ready.begin()->second);
        ready.erase(ready.begin());
      }
      throw;
    }
    for (auto& t : pool) t.join();
  }
  if (opt.show_progress) progress.Finish(written, 0);

  SweepResult r;
  r.points = total;
  r.ran = pending;
  r.threads = threads;
  r.table = table.string();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string SweepPlotScript() {
  return output::PlotScript("ROCKET6_SWEEP_PLOT_SCRIPT", ROCKET6_SWEEP_PLOT_SCRIPT);
}

namespace {

// The sweep directory of a resume from a directory (`sweep --resume DIR`, or `--resume --out
// DIR` without a scenario), or empty.
std::string ResumeDirectory(const SweepRequest& request) {
  if (!request.resume) return {};
  const std::string& given = request.source.file;
  if (given.empty()) return request.out_dir;
  std::error_code ec;
  if (!fs::is_directory(given, ec)) return {};
  if (!request.out_dir.empty() && !fs::equivalent(given, request.out_dir, ec)) {
    throw core::InputError({given, 0, 0, ""},
                           fmt::format("is a sweep's directory and --out names another ({}): "
                                       "give it once, 'sweep --resume DIR'",
                                       request.out_dir));
  }
  return given;
}

// The request of `sweep --resume DIR`: the scenario, --set, --vary, --runs, --seed and
// --max-payload as sweep.json records them. An option given beside it that is not the
// sweep's is refused with one line naming both.
SweepRequest ResumeRequest(const std::string& dir, SweepRequest r) {
  const std::string file = (fs::path(dir) / "sweep.json").string();
  const auto bad = [&](const std::string& key, const std::string& what) {
    throw core::InputError({file, 0, 0, key},
                           fmt::format("{}: rocket6 sweep --resume {} takes the sweep's scenario "
                                       "and options from it (or give them all: the scenario, "
                                       "--vary, ..., --out)",
                                       what, dir));
  };
  const std::optional<std::string> text = config::ReadFileBytes(file);
  if (!text) bad("", "missing");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    bad("", fmt::format("not valid JSON ({})", e.what()));
  }
  if (!j.is_object()) bad("", "not a JSON object");
  for (const char* key : {"scenario", "overrides", "axes", "runs_per_point"}) {
    if (!j.contains(key)) bad(key, "missing");
  }
  std::vector<std::string> overrides, vary;
  int64_t runs = 0;
  std::optional<uint64_t> seed;
  std::optional<trade::PayloadSearchSpec> payload;
  try {
    overrides = j["overrides"].get<std::vector<std::string>>();
    for (const auto& a : j["axes"]) {
      const auto values = a.at("values").get<std::vector<std::string>>();
      vary.push_back(fmt::format("{}={}", a.at("key").get<std::string>(), fmt::join(values, ",")));
    }
    runs = j["runs_per_point"].get<int64_t>();
    if (j.contains("master_seed")) seed = j["master_seed"].get<uint64_t>();
    if (j.contains("max_payload")) {
      payload = trade::PayloadSearchSpec{};
      payload->reserve_kg = j["max_payload"].at("reserve_kg").get<double>();
      payload->precision_kg = j["max_payload"].at("precision_kg").get<double>();
      payload->max_kg = j["max_payload"].at("max_kg").get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    bad("", fmt::format("not a sweep's record ({})", e.what()));
  }
  const auto agree = [&](bool given_here, const std::string& drop, const std::string& asked,
                         const std::string& recorded) {
    if (given_here && asked != recorded) {
      throw core::InputError(
          {file, 0, 0, ""},
          fmt::format("the sweep was flown with {}, not {}: --resume continues it as it was "
                      "(drop {}, or start another sweep in another --out)",
                      recorded, asked, drop));
    }
  };
  const auto options = [](const char* name, const std::vector<std::string>& values) {
    std::vector<std::string> s;
    for (const auto& v : values) s.push_back(fmt::format("{} {}", name, output::ShellQuote(v)));
    return s.empty() ? fmt::format("no {}", name) : fmt::format("{}", fmt::join(s, " "));
  };
  // --vary as its values (a range and its list of values are the same axis).
  std::vector<std::string> asked_vary;
  for (const auto& v : r.vary) {
    const Axis a = ParseAxis(v);
    asked_vary.push_back(fmt::format("{}={}", a.key, fmt::join(a.values, ",")));
  }
  agree(!r.vary.empty(), "--vary", options("--vary", asked_vary), options("--vary", vary));
  agree(!r.source.overrides.empty(), "--set, --step and --integrator (kept as --set)",
        options("--set", r.source.overrides), options("--set", overrides));
  agree(r.runs != 0, "--runs", fmt::format("--runs {}", r.runs), fmt::format("--runs {}", runs));
  agree(r.seed.has_value() && seed.has_value(), "--seed",
        fmt::format("--seed {}", r.seed.value_or(0)), fmt::format("--seed {}", seed.value_or(0)));
  const auto payload_text = [](const std::optional<trade::PayloadSearchSpec>& p) {
    return p ? fmt::format("--max-payload --reserve {} --precision {}", p->reserve_kg,
                           p->precision_kg)
             : std::string("no --max-payload");
  };
  const trade::PayloadSearchSpec defaults;
  const bool payload_given = r.max_payload || r.payload.reserve_kg != defaults.reserve_kg ||
                             r.payload.precision_kg != defaults.precision_kg;
  std::optional<trade::PayloadSearchSpec> asked_payload;
  if (r.max_payload || (payload && payload_given)) asked_payload = r.payload;
  agree(payload_given, "--max-payload, --reserve and --precision", payload_text(asked_payload),
        payload_text(payload));
  r.source.file = mc::ScenarioOfCampaign(j, file);
  r.source.overrides = overrides;
  r.vary = vary;
  r.runs = runs;
  if (seed) r.seed = seed;
  r.max_payload = payload.has_value();
  if (payload) r.payload = *payload;
  r.out_dir = dir;
  return r;
}

// The request as flown: `sweep --resume DIR` completed from its sweep.json; otherwise the
// scenario and --vary are required.
SweepRequest CompleteRequest(const SweepRequest& request) {
  const std::string dir = ResumeDirectory(request);
  if (!dir.empty()) return ResumeRequest(dir, request);
  if (request.source.file.empty()) {
    throw core::InputError({"sweep", 0, 0, ""},
                           "a scenario is required (or --resume DIR, a sweep's directory)");
  }
  if (request.vary.empty()) throw core::InputError({"sweep", 0, 0, ""}, "--vary is required");
  return request;
}

}  // namespace

SweepOptions OptionsOf(const SweepRequest& given) {
  const SweepRequest request = CompleteRequest(given);
  SweepOptions o;
  o.spec.source = request.source;
  for (const auto& v : request.vary) o.spec.axes.push_back(ParseAxis(v));
  o.spec.runs = request.runs;
  o.spec.master_seed = request.seed;
  if (request.max_payload) {
    if (request.runs != 0) {
      throw core::InputError({"--max-payload", 0, 0, ""},
                             "a capability map flies a payload search per point, not a "
                             "campaign: leave out --runs");
    }
    trade::CheckPayloadSpec(request.payload);
    o.spec.payload = request.payload;
  }
  // The syntax here; at most one shard a point in RunSweep, which counts the points.
  if (!request.shard.empty()) o.shard = mc::ParseShard(request.shard, INT64_MAX);
  o.out_dir = runner::DefaultOutDir(request.out_dir, request.source.file, "_sweep");
  o.threads = request.threads;
  o.resume = request.resume;
  o.show_progress = !request.quiet;
  return o;
}

void PrintSweepLine(const SweepRequest& request, const SweepResult& r, int ranks) {
  if (request.quiet) return;
  const std::string on = ranks > 1 ? fmt::format("{} ranks, {} threads each", ranks, r.threads)
                                   : fmt::format("{} threads", r.threads);
  fmt::print("rocket6 sweep: {} points of {}, {} flown now on {} in {:.1f} s: {}\n", r.points,
             request.source.file, r.ran, on, r.wall_time_s, r.table);
  std::fflush(stdout);  // before the plot script's lines
}

int SweepCommand(const SweepRequest& given) {
  const SweepRequest request = CompleteRequest(given);
  const SweepOptions o = OptionsOf(request);
  PrintSweepLine(request, RunSweep(o), 1);
  return output::Plot(o.out_dir, request.plot_script);
}

}  // namespace rocket6::sweep
