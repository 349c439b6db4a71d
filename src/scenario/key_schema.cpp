#include "scenario/key_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "scenario/scenario_loader.hpp"

namespace rocket6::scenario {
namespace fs = std::filesystem;

namespace {

// Branches no shipped scenario takes as it is, each taken by --set overrides of one: the walk
// asks the loader every key it can ask. A key added on a new branch fails the tests
// (tests/unit/test_key_schema.cpp) until a variant here reaches it and it has a meaning.
const std::vector<WalkLoad>& Variants() {
  static const std::vector<WalkLoad> kVariants = {
      {"slv_ballistic.yaml", {"wind={model: constant, ned_mps: [0, 5, 0]}"}},
      {"slv_insertion.yaml", {"turbulence={model: mil_dryden}"}},
      {"slv_insertion_ideal.yaml", {"control.gravity_turn.kick_pitch_deg=62.2"}},
      {"slv_insertion_mc.yaml", {"dispersion.sampling=latin_hypercube"}},
      // Keys read only when given (MapReader::Known declares them).
      {"slv_ballistic.yaml", {"data_path=[nesc]", "initial.launch_azimuth_deg=90"}},
      {"slv_insertion_ideal.yaml",
       {"envelope.alpha_limit_deg=20", "envelope.body_rate_limit_degps=100",
        "envelope.load_limit_g=10", "envelope.qbar_alpha_limit_kpa_deg=500",
        "flight.rcs_dead_zone_deg=1", "flight.rcs_hysteresis_deg=0.5", "flight.rcs_lead_time_s=0.1",
        "flight.rcs_pitch_yaw_moment_max_nm=100", "flight.rcs_roll_moment_max_nm=100",
        "flight.normal_accel_cmd_g=0", "flight.lateral_accel_cmd_g=0",
        "vehicle.stages[0].thrust_scale=1",
        "sequence[0].set={attitude_cmd_deg: [90, 80, 0], lateral_accel_cmd_g: 0, "
        "rcs_lead_time_s: 0.1, rcs_pitch_yaw_moment_max_nm: 100, rcs_roll_moment_max_nm: 100}",
        "sequence[1].when={after_burnout_s: 1}"}},
      {"slv_insertion_ideal.yaml",
       {"guidance.target={perigee_altitude_m: 200000, apogee_altitude_m: 400000, "
        "insertion_altitude_m: 200000}"}},
      {"slv_orbit.yaml",
       {"guidance.kick.cutoff_lead_s=0.5", "initial.epoch_utc=2024-01-01T00:00:00Z",
        "guidance.target.ascending_node_deg=10"}},
  };
  return kVariants;
}

}  // namespace

std::vector<WalkLoad> SchemaWalk(const std::string& scenarios_dir) {
  std::vector<WalkLoad> walk;
  for (const auto& entry : fs::recursive_directory_iterator(scenarios_dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      walk.push_back({entry.path().lexically_relative(scenarios_dir).generic_string(), {}});
    }
  }
  std::sort(walk.begin(), walk.end(),
            [](const WalkLoad& a, const WalkLoad& b) { return a.file < b.file; });
  if (walk.empty()) {
    throw core::InputError({scenarios_dir, 0, 0, ""},
                           "no scenario files (*.yaml) here: rocket6's shipped scenarios/");
  }
  const auto& variants = Variants();
  walk.insert(walk.end(), variants.begin(), variants.end());
  return walk;
}

std::map<std::string, config::KeySpec> WalkKeys(const std::string& scenarios_dir,
                                                const std::string& data_dir) {
  std::map<std::string, config::KeySpec> keys;
  TemplateOptions options;
  options.design_ascent = false;  // the keys read, not a flight
  options.data_dir = data_dir;
  for (const WalkLoad& load : SchemaWalk(scenarios_dir)) {
    const auto t = ScenarioTemplate::FromFile((fs::path(scenarios_dir) / load.file).string(),
                                              load.overrides, options);
    const LoadedScenario& l = t.nominal();
    for (const auto& [path, spec] : l.key_specs) {
      const auto [it, added] = keys.try_emplace(path, spec);
      if (!added) {
        if (it->second.kind.empty()) {
          it->second = spec;  // declared before, read here
        } else {
          config::MergeKeySpec(it->second, spec);
        }
      }
    }
    for (const std::string& known : l.known_keys) keys.try_emplace(config::SchemaPath(known));
  }
  return keys;
}

std::vector<KeyRow> KeysUnder(const std::map<std::string, config::KeySpec>& keys,
                              const std::string& prefix) {
  const auto meanings = KeyMeanings();
  std::vector<KeyRow> rows;
  for (const auto& [path, spec] : keys) {
    if (path.compare(0, prefix.size(), prefix) != 0) continue;
    const auto m =
        std::lower_bound(meanings.begin(), meanings.end(), path,
                         [](const KeyMeaning& a, const std::string& p) { return a.path < p; });
    rows.push_back({path, spec, m != meanings.end() && m->path == path ? m->meaning : ""});
  }
  if (rows.empty()) {
    std::string closest;
    int best = 1 << 30;
    for (const auto& [path, spec] : keys) {
      const int d = config::EditDistance(prefix, path.substr(0, prefix.size()));
      if (d < best) {
        best = d;
        closest = path;
      }
    }
    throw core::InputError({"rocket6 keys", 0, 0, ""},
                           fmt::format("no scenario key starts with {} (the closest: '{}')",
                                       config::QuoteForMessage(prefix), closest));
  }
  return rows;
}

}  // namespace rocket6::scenario
