// Trade studies: a scenario flown over the full factorial grid of some of its keys' values,
// each point a plain run (the dispersed values at their means) or a small Monte Carlo
// campaign, into one table, sweep.csv, with a row per point written as soon as it and every
// point before it are known, so that a killed sweep resumes where it stopped.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mc/shard.hpp"
#include "runner/runner.hpp"
#include "trade/payload_search.hpp"

namespace rocket6::sweep {

/// One varied key and the values it takes, in order, as the text of a --set value (so that
/// each is read, checked and written exactly as the loader reads a --set).
struct Axis {
  std::string key;  ///< dotted key path, e.g. guidance.target.speed_mps
  std::vector<std::string> values;
};

/// Parses one --vary option: KEY=START:STOP:COUNT (COUNT values evenly spaced from START to
/// STOP, both included, COUNT a whole number in [2, 100000]) or KEY=V1,V2,... (the values as
/// written, split at every comma: a value may not hold a bracket or a brace, so a vector or a
/// mapping is varied by its entries, KEY[0]=...). Throws core::InputError naming the option
/// for anything else.
Axis ParseAxis(const std::string& option);

/// How many points the full factorial grid of `axes` has; core::InputError when there are no
/// axes or more than 10^6 points (the limit is in the message).
int64_t PointCount(const std::vector<Axis>& axes);

/// Point k of the grid (0 <= k < PointCount): the index of each axis's value, in row-major
/// order (the last axis varies fastest). Computed, not stored: a sweep of 10^6 points holds
/// one point at a time.
std::vector<std::size_t> PointAt(const std::vector<Axis>& axes, int64_t k);

/// Every point of the grid, PointAt(axes, 0) .. (for tests and small grids).
std::vector<std::vector<std::size_t>> GridPoints(const std::vector<Axis>& axes);

/// The --set overrides of point `point` (the source's own come first).
std::vector<std::string> PointOverrides(const std::vector<Axis>& axes,
                                        const std::vector<std::size_t>& point);

/// What a sweep flies.
struct SweepSpec {
  runner::Source source;  ///< the scenario (YAML) and its overrides, applied before a point's
  std::vector<Axis> axes;
  /// 0: each point is one run with every dispersed value at its mean (simulation.seed's
  /// noise); N > 0: each point is a campaign of N runs (mc::RunCampaign).
  int64_t runs = 0;
  /// The campaigns' master seed (default: the scenario's simulation.seed).
  std::optional<uint64_t> master_seed;
  /// A capability map (rocket6 sweep --max-payload): each point is a maximum-payload search
  /// (trade::SearchMaximumPayload with these reserve, precision and bound; its source is the
  /// point's) instead of a run. Needs runs = 0.
  std::optional<trade::PayloadSearchSpec> payload;
};

/// sweep.csv's columns. Single runs: point, the varied keys, then the columns of a runs.csv
/// row after run and seed (status, reason, envelope_exceeded, BECO, the insertion errors, fuel
/// left, the envelope maxima, ...). Campaigns: point, the varied keys, runs, completed,
/// not_completed, outside_envelope, then <figure>_mean and <figure>_sigma of each figure of
/// runs.csv (the insertion's over the runs that reached one, completed or envelope_exceeded;
/// the others over every run that has the figure).
/// With a payload search per point: point, the varied keys, then CapabilityColumns().
std::vector<std::string> SweepColumns(const SweepSpec& spec);
/// A capability map's columns after the varied keys: the payload found (empty when none),
/// whether it is the search's bound, the trials flown, the status at the answer (or at 0 kg
/// when none) and why not, the answer's margins, its designed kick and envelope peaks, and
/// the check at +1 % with its status.
const std::vector<std::string>& CapabilityColumns();

/// The row of point k (0 <= k < PointCount): its index, its values, then its run's or
/// payload search's cells (single runs and capability maps; a campaign point's row is made
/// from its runs.csv). A pure function of (spec, k): every thread, rank and shard writes the
/// same bytes for it. A point that fails to load or fly is a row with status error; only an
/// interruption (cancel) throws.
std::string PointRow(const SweepSpec& spec, int64_t k, const std::atomic<bool>* cancel);
/// The first cells of point k's row and the comma after them: "k,value,value,".
std::string PointPrefix(const std::vector<Axis>& axes, int64_t k);

/// The points of shard I/N (rocket6 sweep --shard): I, I + N, I + 2N, ... (point k is shard
/// k mod N's), so that neighbouring points, which cost alike, spread over the shards. Without
/// a shard, every point.
int64_t ShardPointCount(int64_t points, const std::optional<mc::Shard>& shard);
/// The point of a shard's row j (0 <= j < ShardPointCount).
int64_t ShardPoint(int64_t j, const std::optional<mc::Shard>& shard);

/// Points flown elsewhere (rocket6-mpi's other ranks, sweep/mpi_sweep.hpp), polled by
/// RunSweep's calling thread (the one that may call MPI) every few milliseconds while its own
/// threads fly other points.
class RemotePoints {
 public:
  virtual ~RemotePoints() = default;
  /// Hands out points taken with `take` (a point still to fly, or none when all are taken)
  /// and returns the rows that came back, (point, PointRow).
  virtual std::vector<std::pair<int64_t, std::string>> Poll(
      const std::function<std::optional<int64_t>()>& take) = 0;
  virtual int ranks() const = 0;  ///< for sweep.json, this rank included
};

struct SweepOptions {
  SweepSpec spec;
  /// Only this shard's points (ShardPoint) into out_dir, for MergeSweepShards.
  std::optional<mc::Shard> shard;
  /// Single-run points and capability maps: some points flown there too (not with runs > 0).
  RemotePoints* remote = nullptr;
  std::string out_dir;
  int threads = 0;      ///< 0: the hardware's concurrency
  bool resume = false;  ///< continue the sweep in out_dir
  bool show_progress = false;
  /// As mc::CampaignOptions::cancel: the points finished in order are kept, then
  /// runner::Interrupted is thrown.
  const std::atomic<bool>* cancel = nullptr;
};

struct SweepResult {
  int64_t points = 0;
  int64_t ran = 0;  ///< flown by this invocation (the others were in sweep.csv)
  int threads = 0;
  double wall_time_s = 0.0;
  std::string table;  ///< sweep.csv's path
};

/// Flies the points into out_dir, each loaded as it is flown (a sweep of 10^6 points starts
/// at once, with progress on stderr when show_progress). Before anything is written:
///  - out_dir is checked (output::CheckResultDirectory, kind kSweep): a regular file, a run or
///    campaign directory, a directory holding the user's files or the scenario, or one of the
///    sweep's names as a symbolic link is refused (core::InputError naming it);
///  - the first point, then each value of each axis once, are loaded, so that a value the
///    scenario refuses is an error naming its key (a combination of values that fails only
///    together is found when its point flies: its row's status is error, its reason why);
///  - an existing sweep.csv is an error unless resume; with resume every line of it is checked
///    (header, each row the point of its line with the point's values and the header's
///    number of cells, no more rows than points; a last line without its newline only when it
///    is the start of its point's row) and sweep.json must hold this sweep's fingerprint: a
///    table that is another sweep's or damaged is refused with file:line and left unchanged;
///  - a sweep.json in a directory with neither sweep.csv nor the marker is the user's: refused.
/// Then the directory is locked for the whole sweep (output::DirectoryLock: a second sweep of
/// it is refused), marked (.rocket6, "rocket6 sweep"), the cut-off last line of a resumed
/// table dropped, and written:
///  - sweep.csv: header, then one row per point in point order, each on disk (fsync) as soon
///    as it and every earlier point are known;
///  - sweep.json: the scenario (as given and its absolute path), its overrides, the axes, runs
///    and master seed, and the fingerprint --resume checks; then how it was flown: threads,
///    ranks (with remote), shard (which --resume checks too);
///  - with runs > 0, points/point_<k>/: each point's campaign (runs.csv, statistics.json, ...),
///    itself resumed when a sweep is.
/// Only the missing points fly. Single-run points fly in parallel on `threads`; a campaign
/// point's runs do.
/// With a shard, sweep.csv holds the shard's points only (its row j point ShardPoint(j)).
SweepResult RunSweep(const SweepOptions& options);

/// The script that draws a sweep's figures: the one $ROCKET6_SWEEP_PLOT_SCRIPT names (tests
/// give their own), else the build's tools/rocket6_sweep_plot.py (output::PlotScript).
std::string SweepPlotScript();

/// rocket6 sweep as a front end asks for it.
struct SweepRequest {
  runner::Source source;          ///< the scenario, its overrides (runner::WithStep applied)
  std::vector<std::string> vary;  ///< the --vary options (ParseAxis)
  int64_t runs = 0;
  std::optional<uint64_t> seed;
  bool max_payload = false;          ///< a capability map: a payload search per point (below)
  trade::PayloadSearchSpec payload;  ///< its reserve, precision and bound
  int threads = 0;
  std::string out_dir;  ///< runner::DefaultOutDir(out_dir, source.file, "_sweep")
  bool resume = false;
  bool quiet = false;
  std::string plot_script = SweepPlotScript();  ///< draws sweep_<key>.png (output::Plot)
  std::string shard;  ///< --shard I/N (mc::ParseShard), at most one shard a point
};

/// The sweep's options as a front end gives them: the --vary axes parsed, --max-payload and
/// --shard checked (core::InputError naming the option), out_dir defaulted.
SweepOptions OptionsOf(const SweepRequest& request);

/// rocket6 sweep: RunSweep, its line on stdout (unless quiet), then its plots. Returns the
/// plot script's exit status. With resume and source.file a directory (or empty, with
/// out_dir), `sweep --resume DIR`: the scenario, overrides, --vary, --runs, --seed and
/// --max-payload come from DIR/sweep.json, and one given that differs is a core::InputError
/// naming both; otherwise a scenario and --vary are required.
int SweepCommand(const SweepRequest& request);

/// Prints rocket6 sweep's line (points, threads or ranks, time, table) on stdout.
void PrintSweepLine(const SweepRequest& request, const SweepResult& r, int ranks);

/// rocket6 mc-merge of sweep shards: checks that the directories are the complete shards of
/// one sweep (each a shard's sweep.json with the same fingerprint, the same values of
/// everything else but threads, ranks and shard, and the same shard count; each shard once,
/// none missing; each sweep.csv with the first's header and exactly its shard's points, each
/// row its point's with the header's cells) and writes into out_dir the sweep.csv one
/// process would have written (the same bytes), sweep.json (with merged_from in place of
/// threads, ranks and shard), the marker and, with --runs, the shards' points/. out_dir is
/// checked as a sweep's (output::CheckResultDirectory, never a shard or inside one) and must
/// not hold a sweep.csv. Throws core::InputError naming the directory or file:line at fault;
/// a refused merge leaves nothing behind in out_dir. Returns the number of points.
int64_t MergeSweepShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

/// rocket6 mc-merge: the shards of a sweep (the first directory holds a sweep.json) are
/// MergeSweepShards, then their figures drawn with plot_script; any others mc::MergeCommand.
int MergeCommand(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                 const std::string& plot_script = SweepPlotScript());

}  // namespace rocket6::sweep
