// The compatibility profile: behaviours of the original ROCKET6G (CADAC++) that shape its
// trajectory, each a named switch that restores it. The native scenarios fly rocket6's own
// physics (every switch off); a translated CADAC deck flies with the profile `rocket6g` (every
// switch on), so that it overlays the original's own time history. docs/deviations.md says, for
// every deviation, whether a switch restores it and what that does to the trajectory.
#pragma once

#include <array>
#include <string_view>

namespace rocket6::sim {

/// One switch per restored behaviour; the comment names its deviation (docs/deviations.md).
struct Compatibility {
  bool autopilot_derivatives_at_alpha =
      false;  ///< 8: slopes at the current alpha, kept near the limit
  bool aero_roll_angle_dangling_else = false;  ///< 5: phi' = 180 deg whenever alpha < 0
  bool pitch_damping_rate_in_deg = false;      ///< 6: clmq times the rate in deg/s
  bool yaw_gain_dnb = false;                   ///< 9: yaw gain k1 with dnb/V
  bool rcs_original_trigger = false;       ///< 10: Schmitt trigger on the previous sample and trend
  bool rcs_euler_angle_errors = false;     ///< 11: attitude hold on Euler-angle differences
  bool air_data_lag_one_step = false;      ///< 36: airspeed one step old in alpha', Mach, q
  bool us76_vacuum_above_84852_m = false;  ///< 3: no air above atmosphere76's last layer
  bool gravity_j2_north_reversed = false;  ///< 37: J2's north component toward the pole
  bool ltg_series_integrals = false;       ///< 20: LTG's series thrust integrals, J's 2/3 = 0
  bool ltg_cutoff_ten_steps = false;       ///< 22: cut-off when tgo < 10 steps, no freeze
  bool ltg_oblique_range_to_go = false;    ///< 35: range to go along ud and uy as if orthogonal
  bool operator==(const Compatibility&) const = default;
};

/// A switch's scenario key (compatibility.<key>) and its place in Compatibility.
struct CompatibilitySwitch {
  std::string_view key;
  bool Compatibility::*flag;
  int deviation;  ///< its row in docs/deviations.md
};

inline constexpr std::array kCompatibilitySwitches = {
    CompatibilitySwitch{"autopilot_derivatives_at_alpha",
                        &Compatibility::autopilot_derivatives_at_alpha, 8},
    CompatibilitySwitch{"aero_roll_angle_dangling_else",
                        &Compatibility::aero_roll_angle_dangling_else, 5},
    CompatibilitySwitch{"pitch_damping_rate_in_deg", &Compatibility::pitch_damping_rate_in_deg, 6},
    CompatibilitySwitch{"yaw_gain_dnb", &Compatibility::yaw_gain_dnb, 9},
    CompatibilitySwitch{"rcs_original_trigger", &Compatibility::rcs_original_trigger, 10},
    CompatibilitySwitch{"rcs_euler_angle_errors", &Compatibility::rcs_euler_angle_errors, 11},
    CompatibilitySwitch{"air_data_lag_one_step", &Compatibility::air_data_lag_one_step, 36},
    CompatibilitySwitch{"us76_vacuum_above_84852_m", &Compatibility::us76_vacuum_above_84852_m, 3},
    CompatibilitySwitch{"gravity_j2_north_reversed", &Compatibility::gravity_j2_north_reversed, 37},
    CompatibilitySwitch{"ltg_series_integrals", &Compatibility::ltg_series_integrals, 20},
    CompatibilitySwitch{"ltg_cutoff_ten_steps", &Compatibility::ltg_cutoff_ten_steps, 22},
    CompatibilitySwitch{"ltg_oblique_range_to_go", &Compatibility::ltg_oblique_range_to_go, 35},
};

/// The profile `rocket6g`: every switch on.
inline Compatibility OriginalProfile() {
  Compatibility c;
  for (const CompatibilitySwitch& s : kCompatibilitySwitches) c.*s.flag = true;
  return c;
}

}  // namespace rocket6::sim
