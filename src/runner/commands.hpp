// The commands a front end runs once it has parsed its arguments, as plain functions of typed
// requests: what `rocket6 run` and `rocket6 import-cadac` do, the console's error line and
// the handling of an interruption. The command line (apps/) only fills the requests.
#pragma once

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "cadac/deck_convert.hpp"
#include "output/output_place.hpp"
#include "runner/runner.hpp"

namespace rocket6::runner {

/// A Source as the command line gives it: the file, its --set overrides (--step and
/// --integrator already in them: WithStep), a deck's --lenient and --physics ("original" or
/// "rocket6"), rocket6's data/ directory; a deck's translation warnings go to stderr.
Source SourceOf(const std::string& file, const std::vector<std::string>& overrides, bool lenient,
                const std::string& physics, const std::string& data_dir);

/// `out` when given, else out/<the file's name without extension><suffix> (the default output
/// directory of run "", mc "_mc" and sweep "_sweep").
std::string DefaultOutDir(const std::string& out, const std::string& file, const char* suffix);

/// rocket6 run of a loaded source.
struct RunRequest {
  std::string scenario;
  std::string out_dir;            ///< DefaultOutDir(out_dir, scenario, "")
  std::optional<int64_t> mc_run;  ///< replay this run of a campaign
  std::optional<uint64_t> seed;   ///< the campaign's master seed
  bool quiet = false;             ///< no summary on stdout
  bool overwrite = false;         ///< write beside the user's files in out_dir
  output::InterruptCleanup* interrupt = nullptr;
  std::string program = "rocket6";  ///< argv[0], for the command that resumes a deck's campaign
};

/// Flies every vehicle of `loaded`, each sampled (validated) and its output directory checked
/// before the first flies, one after the other, each into its own directory; prints each
/// summary (unless quiet), its warnings and an outcome other than completed. Returns the exit
/// status (output::ExitStatusOfRuns). With mc_run or seed it warns that the replay is faithful
/// only to a campaign of the same scenario and settings.
int FlyVehicles(const RunRequest& request, const Loaded& loaded);

/// rocket6 import-cadac: the deck's scenario text of each vehicle written to `out`
/// (WriteTranslations), checked by loading the deck; prints what was written and a MONTE
/// campaign's command. A source that is not a deck is an InputError; an existing file is
/// replaced only with `overwrite`.
int ImportCadac(const Source& deck, const std::string& out, bool overwrite);

/// convert-aero-deck, convert-weather-deck: the deck's tables into `out`
/// (cadac::ConvertDeckCommand), after output::CheckOutputFile: an input, a missing directory,
/// anything but a regular file, and an existing file without `overwrite` are refused.
int ConvertDeck(cadac::DeckKind kind, const std::string& deck, const std::string& out,
                bool overwrite);

/// rocket6 keys: every scenario key whose path starts with `prefix` (scenario::KeysUnder of
/// the schema walk over the scenarios/ beside rocket6's `data_dir`), one aligned line each:
/// path, unit, default, allowed values, meaning; with `json`, a JSON array of objects (key,
/// kind, unit, default, allowed, meaning). Returns 0; a prefix no key has is an InputError.
int KeysCommand(const std::string& prefix, bool json, const std::string& data_dir);

/// Prints `e` as one line ("rocket6: error: ...") on stderr; returns its exit status
/// (output::ExitStatusOfError).
int ReportError(const std::exception& e);

/// A command line the parser refused (`what`, CLI11's message): one line on stderr, the
/// nearest of `commands` when the first argument `first` names none of them
/// (runner::UnknownCommand), else `what`. Returns the exit status of bad input (2).
int ReportUsageError(const std::string& what, const std::string& first,
                     const std::vector<std::string>& commands);

/// From now on SIGINT, SIGTERM and SIGHUP end the process through `cleanup` (which lives until
/// the process exits): they are blocked in every thread (call this before any is started), and
/// a thread of their own takes them, removes what is unfinished, says so on stderr and exits
/// with 128 + the signal's number.
void HandleInterrupts(output::InterruptCleanup* cleanup);

/// SIGXFSZ ignored (every command, and the plot script it starts, inherits it): a write beyond
/// the file size limit (ulimit -f) then fails with EFBIG, which the writer reports as an
/// OutputError, and the unfinished result is removed as after any failed write, instead of the
/// process being killed without a word and leaving its staging directory behind.
void IgnoreFileSizeSignal();

}  // namespace rocket6::runner
