#include "output/output_place.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace rocket6::output {
namespace fs = std::filesystem;
namespace {

const char* KindOfFile(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular:
      return "a regular file";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::symlink:
      return "a symbolic link";
    default:
      return "not a directory";
  }
}

const char* KindName(ResultKind k) {
  return k == ResultKind::kRun ? "a run directory ('rocket6 run')"
                               : "a Monte Carlo campaign ('rocket6 mc')";
}

// The kind a directory's marker names, or what its files say when it has none (a result
// written before markers existed); empty when neither.
std::vector<ResultKind> KindsOf(const fs::path& dir, const std::vector<std::string>& names) {
  const auto has = [&](const char* n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  if (has(kMarkerFile)) {
    std::ifstream in(dir / kMarkerFile);
    std::string line;
    std::getline(in, line);
    if (line == "rocket6 run") return {ResultKind::kRun};
    if (line == "rocket6 mc") return {ResultKind::kCampaign};
    return {};
  }
  std::vector<ResultKind> kinds;
  if (has("summary.json") && has("trajectory.csv")) kinds.push_back(ResultKind::kRun);
  if (has("campaign.json") || has("runs.csv")) kinds.push_back(ResultKind::kCampaign);
  return kinds;
}

// A temporary file of config::WriteFileAtomically (".NAME.tmp-PID") left by a killed writer.
bool IsTemporary(const std::string& name) {
  return name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos;
}

fs::path Absolute(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : a;
}

// Whether `inner` is `outer` or lies below it.
bool Within(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end() || (std::next(o) == outer.end() && o->empty());
}

std::string Listed(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  constexpr std::size_t kShown = 3;
  std::string s = fmt::format(
      "{}", fmt::join(names.begin(), names.begin() + std::min(kShown, names.size()), ", "));
  if (names.size() > kShown) s += fmt::format(" and {} more", names.size() - kShown);
  return s;
}

}  // namespace

const std::vector<std::string>& OwnedNames(ResultKind kind) {
  static const std::vector<std::string> kRun = {kMarkerFile,
                                                "trajectory.csv",
                                                "summary.json",
                                                "scenario_effective.yaml",
                                                "imported_scenario.yaml",
                                                "trajectory.png",
                                                "columns.png",
                                                "trajectory.kml",
                                                "trajectory.czml"};
  static const std::vector<std::string> kCampaign = {kMarkerFile,
                                                     ".rocket6.lock",
                                                     "runs.csv",
                                                     "statistics.json",
                                                     "campaign.json",
                                                     "scenario_effective.yaml",
                                                     "imported_scenario.yaml",
                                                     "traces",
                                                     "insertion_errors.png",
                                                     "traces.png"};
  return kind == ResultKind::kRun ? kRun : kCampaign;
}

std::string MarkerText(ResultKind kind) {
  return fmt::format(
      "{}\n# This directory holds rocket6's result; rocket6 replaces the files it lists in its "
      "manual (README, 'Outputs and overwriting') and no others.\n",
      kind == ResultKind::kRun ? "rocket6 run" : "rocket6 mc");
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;
  return Absolute(a) == Absolute(b);
}

Place CheckResultDirectory(const std::string& dir, ResultKind kind,
                           const std::vector<std::string>& inputs, bool overwrite) {
  const auto refuse = [&](const std::string& why) { throw core::InputError({dir, 0, 0, ""}, why); };
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) {
    const fs::path parent = Absolute(dir).parent_path();
    const fs::file_status pst = fs::status(parent, ec);
    if (fs::exists(pst) && !fs::is_directory(pst)) {
      refuse(fmt::format("cannot create the output directory: {} is {}", parent.string(),
                         KindOfFile(pst.type())));
    }
    return Place::kNew;
  }
  if (!fs::is_directory(st)) {
    refuse(
        fmt::format("is {}, not an output directory: refusing to replace it (use another "
                    "--out)",
                    KindOfFile(st.type())));
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename());
  if (ec) refuse(fmt::format("cannot read the output directory: {}", ec.message()));
  const fs::path here = Absolute(dir);
  for (const auto& input : inputs) {
    const fs::path in = Absolute(input);
    if (!overwrite && Within(in, here)) {
      refuse(fmt::format("{} the input {}: refusing to replace it (use another --out)",
                         in.parent_path() == here ? "is the directory of" : "holds", input));
    }
  }
  const std::vector<ResultKind> kinds = KindsOf(dir, names);
  const ResultKind other = kind == ResultKind::kRun ? ResultKind::kCampaign : ResultKind::kRun;
  if (std::find(kinds.begin(), kinds.end(), other) != kinds.end() &&
      std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    refuse(fmt::format("is {}, not {}: refusing to replace it (use another --out)", KindName(other),
                       KindName(kind)));
  }
  const bool marked = std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
  const std::vector<std::string>& owned = OwnedNames(kind);
  std::vector<std::string> foreign, clash;
  for (const auto& n : names) {
    const bool ours_by_name = std::find(owned.begin(), owned.end(), n) != owned.end();
    if (marked && (ours_by_name || IsTemporary(n))) continue;
    foreign.push_back(n);
    if (ours_by_name) clash.push_back(n);
  }
  if (names.empty()) return Place::kNew;
  if (foreign.empty()) return Place::kOurs;
  if (!overwrite) {
    refuse(fmt::format(
        "holds files rocket6 did not write ({}): refusing to replace them "
        "(use another --out{})",
        Listed(foreign), kind == ResultKind::kRun ? ", or --overwrite to write beside them" : ""));
  }
  if (!clash.empty()) {
    refuse(
        fmt::format("holds {}, which rocket6 did not write: even --overwrite never replaces "
                    "a file of the user's",
                    Listed(clash)));
  }
  return Place::kShared;
}

void InterruptCleanup::Add(const std::string& path) {
  const std::lock_guard lock(mutex_);
  paths_.push_back(path);
}

void InterruptCleanup::Drop(const std::string& path) {
  const std::lock_guard lock(mutex_);
  paths_.erase(std::remove(paths_.begin(), paths_.end(), path), paths_.end());
}

void InterruptCleanup::SetReport(std::function<std::vector<std::string>()> report) {
  const std::lock_guard lock(mutex_);
  report_ = std::move(report);
}

std::vector<std::string> InterruptCleanup::CleanUp() {
  const std::lock_guard lock(mutex_);
  std::vector<std::string> lines;
  for (const auto& p : paths_) {
    std::error_code ec, status_ec;
    // A file being written by another thread may appear in a directory while it is removed:
    // a second pass takes it.
    for (int pass = 0; pass < 3 && fs::exists(fs::symlink_status(p, status_ec)); ++pass) {
      fs::remove_all(p, ec);
    }
    lines.push_back(ec ? fmt::format("could not remove {}: {}", p, ec.message())
                       : fmt::format("removed the unfinished {}", p));
  }
  if (report_) {
    for (auto& l : report_()) lines.push_back(std::move(l));
  }
  return lines;
}

}  // namespace rocket6::output
