#pragma once

#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "output/fields.hpp"
#include "output/output_place.hpp"
#include "output/run_record.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::output {

/// An output directory that appears whole or not at all: files are written into a staging
/// directory beside it, and Commit() renames it into place (replacing an older result of a
/// run, recognised by its marker; output_place.hpp says what else is refused, before anything
/// is written). With `overwrite` into a directory holding the user's files, Commit() moves
/// the run's files in one by one and keeps the others. Without Commit() the destructor
/// removes the staging directory, as does an interruption when `interrupt` is given.
class OutputDirectory {
 public:
  explicit OutputDirectory(std::string final_dir, const std::vector<std::string>& inputs = {},
                           bool overwrite = false, InterruptCleanup* interrupt = nullptr);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  std::string File(const std::string& name) const;
  void Commit();
  const std::string& final_dir() const { return final_dir_; }

 private:
  std::string final_dir_;
  std::string staging_dir_;
  std::vector<std::string> inputs_;
  Place place_ = Place::kNew;
  InterruptCleanup* interrupt_ = nullptr;
  bool committed_ = false;
};

/// Writes trajectory.csv: the header of the selected kTrajectoryColumns (all by default, else
/// SelectColumns' indices), then one row per sample.
/// The rows are formatted and written by a thread of the writer's own, so that a run's
/// simulation does not wait for its text output: Record copies the sample into a bounded
/// queue (allocated once; it waits only when the queue is full) and returns.
class CsvTrajectoryWriter : public sim::Recorder {
 public:
  explicit CsvTrajectoryWriter(const std::string& file, std::vector<std::size_t> columns = {});
  ~CsvTrajectoryWriter() override;
  CsvTrajectoryWriter(const CsvTrajectoryWriter&) = delete;
  CsvTrajectoryWriter& operator=(const CsvTrajectoryWriter&) = delete;
  void Record(const sim::Observation& o) override;
  /// Writes what is queued and closes the file; throws when anything could not be written.
  void Close();
  /// The errno of the first failed write or close (0 if none), read after Close: EFBIG is the
  /// file size limit (ulimit -f).
  int write_errno() const { return write_errno_; }

 private:
  void WriteRows();  // the writer thread
  void Stop();       // lets the writer thread finish the queue and joins it

  static constexpr std::size_t kQueueSize = 160;
  static constexpr std::size_t kBatch = 64;  ///< rows the writer thread waits for
  std::FILE* f_ = nullptr;
  std::string file_;
  std::vector<std::size_t> columns_;     ///< indices into kTrajectoryColumns
  std::vector<sim::Observation> queue_;  ///< a ring of kQueueSize samples
  std::size_t head_ = 0, count_ = 0;     ///< guarded by mutex_
  bool closing_ = false;                 ///< guarded by mutex_
  bool write_failed_ = false;            ///< set by the writer thread
  int write_errno_ = 0;                  ///< its errno, for the message
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread writer_;
};

/// summary.json's "envelope": peaks with their times (output units: deg, kPa deg, g, deg/s,
/// Pa), the time outside the aero tables, the table look-ups outside their data, the limits
/// (null where not checked) and the limits exceeded.
nlohmann::json EnvelopeJson(const sim::EnvelopeLimits& limits, const sim::EnvelopeReport& e);

/// summary.json content: status, events, the insertion (of `record`, kResultFields), the
/// final state, wall time.
nlohmann::json MakeSummary(const sim::Scenario& scenario, const sim::VehicleSim& sim,
                           const RunRecord& record, double wall_time_s);

/// This process's peak resident set so far, KiB (VmHWM of /proc/self/status), or -1 where the
/// system does not say. Unlike a parent's rusage of the child, it does not count what the
/// parent had resident when it forked.
long PeakResidentKib();

}  // namespace rocket6::output
