// The original CADAC++ ROCKET6 input deck (input.asc; MODELS.md sections 7-8) translated into
// rocket6's native YAML scenario, which the strict scenario loader then reads like any other.
// The mapping of the ROCKET6 vehicle's module variables onto scenario keys is in
// docs/cadac_decks.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenario/scenario_loader.hpp"

namespace rocket6::cadac {

struct CadacImportOptions {
  /// Unknown deck variables are warnings (on `warnings`) instead of errors.
  bool lenient = false;
  /// rocket6's data directory (holding slv/aero_deck.yaml and slv/weather_wallops.yaml), to
  /// which the original's AERO_DECK and WEATHER_DECK files are mapped. Absolute, so that the
  /// scenario can be written anywhere.
  std::string data_dir;
  /// false (the default): the deck flies as the original flies it, with its own values and
  /// the compatibility profile `rocket6g` (sim/compatibility.hpp). true: rocket6's own
  /// physics, with the values the native scenarios fly where the deck's do not reach the
  /// target there (docs/deviations.md 23, 24, 34), each replacement a warning.
  bool rocket6_physics = false;
};

/// One vehicle (HYPER6 block) of a deck as a scenario.
struct CadacScenario {
  std::string yaml;  ///< the scenario text, with comments naming the deck lines
  std::string name;  ///< scenario name: the deck's file stem (and the vehicle number)
  /// For each line of `yaml` (0-based), the deck line it came from (0: none), so that a
  /// loader error in the translation can be reported at the deck's line.
  std::vector<int> deck_lines;
};

/// A translated deck.
struct CadacDeck {
  std::string file;
  std::string title;
  int64_t monte_runs = 0;  ///< MONTE N: 0 = means only, 1 = one stochastic run, N > 1 a campaign
  uint64_t monte_seed = 1;
  std::vector<CadacScenario> vehicles;
  std::vector<std::string> warnings;  ///< "file:line: ..." lines, for stderr
};

/// True when `file` is an input deck rather than a YAML scenario: its name ends in .asc, or
/// its first word is TITLE.
bool IsCadacDeck(const std::string& file);

/// Reads and translates a deck. Every problem throws core::InputError naming the deck's file
/// and line: a grammar error, a variable rocket6 does not know (with the closest known name;
/// a warning with `lenient`), a mode or event rocket6 cannot fly, a data deck other than the
/// SLV's.
CadacDeck ImportCadacDeck(const std::string& file, const CadacImportOptions& options);

/// One translated vehicle as a scenario template, read by the strict loader from the
/// translation in memory, with `overrides` applied like `rocket6 run --set`. A loader error
/// is reported at the deck line the offending value came from.
scenario::ScenarioTemplate LoadCadacTemplate(const CadacDeck& deck, std::size_t vehicle,
                                             const std::vector<std::string>& overrides);

/// LoadCadacTemplate(deck, vehicle, overrides).Sample(options.run_seed), errors likewise
/// reported at the deck's lines.
scenario::LoadedScenario LoadCadacScenario(const CadacDeck& deck, std::size_t vehicle,
                                           const std::vector<std::string>& overrides,
                                           const scenario::LoadOptions& options = {});

}  // namespace rocket6::cadac
