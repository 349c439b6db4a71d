#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scenario/data_files.hpp"
#include "scenario/dispersion.hpp"
#include "sim/scenario.hpp"

namespace rocket6::scenario {

/// A scenario as loaded: the validated parameters, every value as used (defaults filled in),
/// and the dotted names of every key the schema knows on the branches this scenario took.
struct LoadedScenario {
  sim::Scenario scenario;
  YAML::Node effective;
  std::set<std::string> known_keys;
  /// What the schema asked of each key read (config::SchemaPath -> unit, default, range).
  std::map<std::string, config::KeySpec> key_specs;
  /// The values of the keys written as distributions, as this run has them (drawn, or their
  /// means), in the order first read.
  std::vector<DispersedValue> dispersed;
  /// dispersion.correlations as written (the template checks them against its distributions).
  std::vector<CorrelationSpec> correlations;
  /// dispersion.sampling latin_hypercube: its dispersion.strata; 0 for plain random draws.
  int64_t latin_hypercube_strata = 0;
};

/// How a ScenarioTemplate is loaded.
struct TemplateOptions {
  TableReader tables;  ///< reads its table files (LoadTableFile when empty)
  /// false: no ascent design flown at load (sim::MissionRequest::design_ascent).
  bool design_ascent = true;
  /// rocket6's data/, the last directory of the data path (DefaultDataPath); empty: the
  /// source tree's, built in (ROCKET6_DATA_DIR). The Python package passes the copy it ships.
  std::string data_dir;
};

/// A scenario loaded once, the template of its runs: the text parsed and checked, the --set
/// overrides applied, the data files it names parsed, its distributions found, and the
/// scenario with every distribution at its mean. Runs are sampled from it, each with its own
/// seed, without parsing anything again. Sample may be called from several threads at once.
class ScenarioTemplate {
 public:
  /// Loads and validates a scenario file. Every problem throws core::InputError with file,
  /// line, column, key and what was expected.
  static ScenarioTemplate FromFile(const std::string& file,
                                   const std::vector<std::string>& overrides,
                                   const TemplateOptions& options = {});
  /// As FromFile, from text in memory: `file` names it in messages, relative data-file paths
  /// resolve in `directory`.
  static ScenarioTemplate FromText(const std::string& text, const std::string& file,
                                   const std::string& directory,
                                   const std::vector<std::string>& overrides,
                                   const TemplateOptions& options = {});

  /// A run: with a run seed, every distribution takes its draw from its own stream of that
  /// seed (scenario/dispersion.hpp) and the run flies with it (scenario.run.seed = run_seed,
  /// shown in the effective configuration); a draw outside its key's range throws
  /// core::InputError. Without a run seed: the nominal scenario (the means, simulation.seed).
  LoadedScenario Sample(std::optional<uint64_t> run_seed) const;
  /// Run `index` of the campaign with `master_seed`: its run seed is core::MixSeed(master_seed,
  /// index), and with dispersion.sampling latin_hypercube its draws are the run's strata
  /// (LatinHypercube). Sample(seed) of such a template, which cannot know the run's place, is
  /// an InputError.
  LoadedScenario SampleRun(uint64_t master_seed, int64_t index) const;
  /// dispersion.strata with Latin hypercube sampling, else 0.
  int64_t latin_hypercube_strata() const { return nominal_.latin_hypercube_strata; }

  /// The scenario with every distribution at its mean, and its effective configuration.
  const LoadedScenario& nominal() const { return nominal_; }
  /// The scenario's distributions, in the order first read.
  const std::vector<Dispersion>& dispersions() const { return dispersions_; }
  const std::string& file() const { return file_; }
  /// The data files the scenario names (tables, CSV): inputs no output may replace.
  std::vector<std::string> data_files() const { return files_.Paths(); }
  /// What the overrides did beyond setting their key, for the console: "--set
  /// guidance.target.perigee_altitude_m replaces the file's radius_m, ..." (a target's form).
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  ScenarioTemplate() = default;
  config::ReaderContext Context() const;
  LoadedScenario Draw(uint64_t run_seed, const LatinHypercube* lhs) const;

  std::string file_;
  std::string directory_;
  /// ROCKET6_DATA_PATH's directories, then rocket6's data/ (the scenario's data_path goes
  /// before them).
  std::vector<std::string> data_path_;
  std::map<std::string, std::string> found_files_;  ///< where the load found each data file
  YAML::Node root_;                                 ///< the text's tree with the overrides applied
  std::map<std::string, std::string> overrides_;
  std::vector<std::string> notes_;
  DataFiles files_;
  std::vector<Dispersion> dispersions_;
  CorrelatedDraws correlated_;
  LoadedScenario nominal_;
  bool design_ascent_ = true;  ///< TemplateOptions::design_ascent
  std::shared_ptr<std::mutex> tree_mutex_ = std::make_shared<std::mutex>();
};

/// How LoadScenario resolves the scenario's distributions.
struct LoadOptions {
  /// ScenarioTemplate::Sample's run seed.
  std::optional<uint64_t> run_seed;
  /// false: no ascent design flown at load (sim::MissionRequest::design_ascent).
  bool design_ascent = true;
};

/// ScenarioTemplate::FromFile(file, overrides).Sample(options.run_seed), for a single run.
LoadedScenario LoadScenario(const std::string& file, const std::vector<std::string>& overrides,
                            const LoadOptions& options = {});

/// Where a data file given by a relative path is looked for when the scenario's folder (then the
/// scenario's data_path) does not have it: the directories of the environment variable
/// ROCKET6_DATA_PATH (separated by ':'), then rocket6's own data/ directory: `data_dir`, or
/// the source tree's (built in) when it is empty.
std::vector<std::string> DefaultDataPath(const std::string& data_dir = {});

/// The effective configuration as YAML text (full double precision).
std::string EmitYaml(const YAML::Node& node);

/// A UTC time of initial.epoch_utc's form, "YYYY-MM-DDTHH:MM:SS[.s...]Z".
struct UtcTime {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  double second = 0.0;  ///< [0, 61): a leap second's 60.x is a time
};

/// `text` as a UTC time, or nothing when it is not one: exactly four, two, two, two, two and
/// two digits (with an optional fraction of digits) in the form above, a year of 1900-2100
/// (the range the sidereal angle's series is used in), a month of 1-12, a day that month has
/// (February 29 only in a leap year of the Gregorian calendar), hours 0-23, minutes 0-59 and
/// seconds below 61. Nothing is normalised: 2023-02-29 is no date, not March 1. When the
/// form is right but a field is out of its range, `why` (if given) says which, e.g.
/// "February 2023 has days 1 to 28".
std::optional<UtcTime> ParseUtc(std::string_view text, std::string* why = nullptr);

}  // namespace rocket6::scenario
