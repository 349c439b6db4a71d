// Where a command may write without destroying a user's data: result directories recognised by
// the marker rocket6 writes into them, and the clean-up of an interrupted process.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace rocket6::output {

/// The two kinds of result directory: a run's (rocket6 run) and a campaign's (rocket6 mc).
enum class ResultKind { kRun, kCampaign };

/// The marker file of a result directory: its first line names the kind ("rocket6 run" or
/// "rocket6 mc"). A directory without it is not rocket6's to replace.
inline constexpr const char* kMarkerFile = ".rocket6";

/// The names a result of this kind writes into its directory (the marker included): in a
/// marked directory these are rocket6's, anything else is the user's.
const std::vector<std::string>& OwnedNames(ResultKind kind);

/// What the checked directory is.
enum class Place {
  kNew,     ///< absent, or empty: the result becomes it
  kOurs,    ///< a previous result of this kind and nothing else: replaced whole
  kShared,  ///< --overwrite into a directory with the user's files: rocket6's files are moved
            ///< in one by one, the user's are kept
};

/// Checks that `dir` may receive a result of `kind`. Refused with core::InputError naming dir
/// (exit status 2): anything that is not a directory (a file, a device, a FIFO, a symbolic
/// link); a directory of the other kind (a campaign given to run, a run given to mc); a
/// directory holding files rocket6 did not write, or one of `inputs` (the scenario's own
/// directory, or one above it), unless `overwrite` (which still never replaces a file
/// rocket6 did not write, nor an input). A directory written before markers existed is
/// recognised by its files (summary.json and trajectory.csv; campaign.json and runs.csv).
Place CheckResultDirectory(const std::string& dir, ResultKind kind,
                           const std::vector<std::string>& inputs, bool overwrite);

/// The marker's text for a kind.
std::string MarkerText(ResultKind kind);

/// Whether two paths name the same file (or would: the same absolute, normalised path).
bool SamePath(const std::string& a, const std::string& b);

/// What an interrupted process (SIGINT, SIGTERM, SIGHUP) undoes before it exits: the staging
/// directories and partial files it registered, and the lines it prints (a campaign says how
/// many runs are on disk and how to resume). Thread-safe: the signal's thread calls CleanUp
/// while the others run; Hold keeps it off while a result is being committed.
class InterruptCleanup {
 public:
  void Add(const std::string& path);
  void Drop(const std::string& path);
  /// Called at an interruption, after the paths are removed: the lines to print.
  void SetReport(std::function<std::vector<std::string>()> report);
  std::unique_lock<std::mutex> Hold() { return std::unique_lock(mutex_); }
  /// Removes every registered path and returns what to print (the signal's thread).
  std::vector<std::string> CleanUp();

 private:
  std::mutex mutex_;
  std::vector<std::string> paths_;
  std::function<std::vector<std::string>()> report_;
};

}  // namespace rocket6::output
