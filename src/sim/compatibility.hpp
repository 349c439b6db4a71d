// The compatibility profile: behaviours of the original ROCKET6G (CADAC++) that shape its
// trajectory, each a named switch that restores it. The native scenarios fly rocket6's own
// physics (every switch off); a translated CADAC deck flies with the profile `rocket6g` (every
// switch on), so that it overlays the original's own time history. docs/deviations.md says, for
// every deviation, whether a switch restores it and what that does to the trajectory.
//
// Each switch has one name: its scenario key (compatibility.<key>) is the name of the flag it
// sets in the parameters of the one module it changes. The switches are set by the mission step
// (sim/mission.hpp), never by the loader, so that no value read is written over afterwards.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace rocket6::sim {

struct Scenario;

/// A switch: its key, its row in docs/deviations.md, and what it sets (the flag of the same
/// name in its module's parameters).
struct CompatibilitySwitch {
  std::string_view key;
  int deviation;
  void (*set)(Scenario& s, bool on);
  /// Why the switch, turned on, cannot change this scenario (a module it does not fly) or
  /// contradicts one of its keys; nullptr when it applies. The loader refuses a switch given
  /// on by name with this reason (the profile turns every switch on and is not refused).
  const char* (*inapplicable)(const Scenario& s) = nullptr;
};

inline constexpr std::size_t kCompatibilitySwitchCount = 13;

/// Every switch, in the order the scenario schema lists them.
extern const std::array<CompatibilitySwitch, kCompatibilitySwitchCount> kCompatibilitySwitches;

/// The switches' values, in the order of kCompatibilitySwitches; all off: rocket6's own physics.
using CompatibilitySettings = std::array<bool, kCompatibilitySwitchCount>;

/// The profile `rocket6g`: every switch on.
CompatibilitySettings OriginalProfile();

/// Sets every switch's flag into s (a switch of the SLV's ways does nothing for other vehicles).
void ApplyCompatibility(const CompatibilitySettings& settings, Scenario& s);

}  // namespace rocket6::sim
