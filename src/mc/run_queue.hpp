// The runs of a campaign between the workers that fly them (threads, MPI ranks) and the one
// writer of runs.csv: handed out in run order, in batches, never too far ahead of the first row
// not yet written, so that the rows waiting for an earlier one stay bounded whatever the
// number of runs.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace rocket6::mc {

/// Run indices [begin, end) of a campaign (all of it, or a shard).
struct RunRange {
  int64_t begin = 0;
  int64_t end = 0;
  int64_t size() const { return end - begin; }
  bool empty() const { return end <= begin; }
};

/// Rows that were next in run order, taken together by the writer.
struct RowBatch {
  std::string text;  ///< the rows, each ending in '\n'
  int64_t rows = 0;
  int64_t not_completed = 0;  ///< of those, the runs whose status is not completed
};

/// Thread-safe. Runs are handed out in increasing order, at most `window` ahead of the next
/// row to write (bounded buffering: a slow run holds back at most `window` finished rows, and
/// the workers wait rather than pile more up). Delivery never blocks.
class RunQueue {
 public:
  /// `runs` still to fly (runs.begin is the first row not yet written); window >= 1.
  RunQueue(RunRange runs, int64_t window);

  /// Up to n runs to fly next, waiting while the window is full; empty when every run has
  /// been handed out or Stop was called.
  RunRange Take(int64_t n);
  /// As Take, but never waits: empty also when the window is full (see exhausted()).
  RunRange TryTake(int64_t n);
  /// Every run has been handed out.
  bool exhausted() const;

  /// A finished run's row (no newline), in any order.
  void Deliver(int64_t run, std::string row, bool completed);

  /// The writer: waits up to `timeout` for the next row in order, then takes it and every
  /// row after it that is ready.
  RowBatch TakeReady(std::chrono::milliseconds timeout);
  /// Finished rows waiting for an earlier one (for the progress line).
  int64_t waiting() const;
  /// Every row has been taken by the writer.
  bool finished() const;

  /// Wakes and releases every worker waiting in Take (the campaign is being abandoned).
  void Stop();

 private:
  RunRange TakeLocked(int64_t n);

  mutable std::mutex mu_;
  std::condition_variable work_cv_;   ///< a worker may take more
  std::condition_variable ready_cv_;  ///< the next row may have arrived
  const RunRange runs_;
  const int64_t window_;
  int64_t next_;     ///< next run to hand out
  int64_t written_;  ///< next row the writer takes
  bool stopped_ = false;
  std::map<int64_t, std::pair<std::string, bool>> ready_;  ///< run -> (row, completed)
};

/// Workers outside this process (MPI ranks) that the campaign's writer drives: it calls Poll
/// between the rows it writes, from its own thread only.
class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  /// Hands runs of `queue` to the remote workers that asked for some and delivers the rows
  /// they sent back; never waits. True when anything arrived or left.
  virtual bool Poll(RunQueue& queue) = 0;
  /// Worker threads in all, across the remote workers (for campaign.json and the summary).
  virtual int remote_threads() const = 0;
  /// Processes in the campaign, this one included.
  virtual int ranks() const = 0;
};

}  // namespace rocket6::mc
