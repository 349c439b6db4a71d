// The scenario keys as a table (rocket6 keys): each key's unit, default and allowed values are
// what the loader's own reads record (config::KeySpec) on a walk through every branch of the
// schema; its one line of meaning is KeyMeanings(), one table beside the loader. Tests hold
// the three together: every key the walk reaches has a meaning, every meaning names a key the
// walk reaches, and docs/scenarios.md documents each.
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config/yaml_reader.hpp"

namespace rocket6::scenario {

/// One key's line of meaning, by its config::SchemaPath.
struct KeyMeaning {
  std::string_view path;
  std::string_view meaning;
};
/// Every scenario key's meaning, sorted by path (key_meanings.cpp).
std::span<const KeyMeaning> KeyMeanings();

/// One load of the schema walk: a shipped scenario (relative to scenarios/) with overrides
/// that take it down branches no shipped scenario takes as it is.
struct WalkLoad {
  std::string file;
  std::vector<std::string> overrides;
};
/// Every .yaml under `scenarios_dir` as it is (in path order), then the variants.
std::vector<WalkLoad> SchemaWalk(const std::string& scenarios_dir);

/// The keys the loader asks on the schema walk, each with its spec merged over every load
/// (config::MergeKeySpec); a key only declared (MapReader::Known) has an empty spec. Loads
/// with rocket6's data/ `data_dir` (empty: the source tree's) and no ascent design.
std::map<std::string, config::KeySpec> WalkKeys(const std::string& scenarios_dir,
                                                const std::string& data_dir = {});

/// A key as rocket6 keys lists it.
struct KeyRow {
  std::string path;
  config::KeySpec spec;
  std::string_view meaning;  ///< empty when the table has none (a test refuses that)
};
/// The rows of `keys` whose path starts with `prefix` (all for an empty one), in path order.
/// None is an InputError naming the prefix and the closest key.
std::vector<KeyRow> KeysUnder(const std::map<std::string, config::KeySpec>& keys,
                              const std::string& prefix);

}  // namespace rocket6::scenario
