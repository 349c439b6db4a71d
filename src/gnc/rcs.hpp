// Reaction control system: on/off thrusters switched by a Schmitt trigger on a rate-lead error
// (the original's rcs module with rcs_type 2, MODELS.md 10.15).
//
// Thresholds implemented (per axis, error e in rad; dz = dead zone, hy = hysteresis):
//   on  threshold  e_on  = (dz + hy)/2: the output becomes +1 when e > e_on, -1 when e < -e_on;
//   off threshold  e_off = (dz - hy)/2: an active +1 (-1) output stays on until e < e_off
//                                       (e > -e_off), then turns 0.
// Between e_off and e_on the output keeps its previous value (the latch). So dz is the full
// width of the dead band measured at the mean switching level (+-dz/2), and hy is the width of
// the hysteresis loop (e_on - e_off). Deck: dz = 0.4 deg, hy = 0.1 deg -> on beyond 0.25 deg,
// off below 0.15 deg. A jump across the band (e > e_on to e < -e_on) switches +1 -> -1 at once.
//
// Relation to the original's rcs_schmitt (MODELS.md 10.15): it has no latch; it computes
// trigger = (dz side + hy trend)/2 with side = sign(e_old), trend = sign(e_new - e_old) and
// fires when e_old is beyond the trigger on its side. On a monotone ramp this gives the same two
// levels: rising |e| turns on at (dz + hy)/2, falling |e| turns off at (dz - hy)/2. It differs
// (1) by deciding from the previous sample e_old (one tick of lag; MODELS.md 12, item 12) where
// this decides from the current sample; (2) inside the band, where its output follows the trend
// instead of the history: a falling |e| inside the band switches on even from off, a rising or
// constant one switches off even from on, so noise in e can toggle the thrusters every tick
// (the original's pitch/yaw thrusters switch ~22 000 times per flight, MODELS.md 12); this
// latch does not chatter there;
// (3) at equality: the original fires at e_old = trigger (>=); this switches on only strictly
// beyond e_on and off only strictly inside e_off.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/constants.hpp"

namespace rocket6::gnc {

/// Schmitt trigger of one axis. Preconditions: 0 <= hysteresis_rad <= dead_zone_rad.
struct SchmittTriggerParams {
  /// Defaults in the scenario's unit (control.rcs.dead_zone_deg, hysteresis_deg).
  static constexpr double kDefaultDeadZoneDeg = 0.4;    ///< deck dead_zone
  static constexpr double kDefaultHysteresisDeg = 0.1;  ///< deck hysteresis

  double dead_zone_rad = kDefaultDeadZoneDeg * core::kDegToRad;     ///< dz [rad]
  double hysteresis_rad = kDefaultHysteresisDeg * core::kDegToRad;  ///< hy [rad]
  /// The original's rcs_schmitt instead of the latch (docs/deviations.md 10): see
  /// OriginalSchmittTrigger.
  bool rcs_original_trigger = false;
};

/// e_on = (dz + hy)/2 [rad].
double SchmittOnThreshold(const SchmittTriggerParams& p);
/// e_off = (dz - hy)/2 [rad].
double SchmittOffThreshold(const SchmittTriggerParams& p);

/// The latch: next output in {-1, 0, +1} from the previous output and the current error e
/// [rad], with the thresholds of the file comment. Pure.
int SchmittTrigger(int previous_output, double error_rad, const SchmittTriggerParams& p);

/// The original's trigger (MODELS.md 10.15, the file comment's three differences): from the
/// previous sample e_old and the trend to the current one, with side = sign(e_old) and
/// trend = sign(e_new - e_old) (sign(0) = +1, as the original's), the threshold is
/// (dz side + hy trend)/2 and the output is +1 when side = +1 and e_old >= it, -1 when
/// side = -1 and e_old <= it, else 0. No memory of the previous output. Pure.
int OriginalSchmittTrigger(double error_rad, double previous_error_rad,
                           const SchmittTriggerParams& p);

/// Switching function of one axis, e = command - (lead_time * rate + angle) [rad]
/// (the original's e_roll = phibdcomx - (rcs_tau ppcx + phibdcx), in rad and rad/s here).
/// No angle wrapping: callers with angles near +-pi must wrap command - angle themselves.
double SwitchingError(double command_rad, double angle_rad, double rate_radps, double lead_time_s);

/// RCS parameters for one flight phase (per-stage values are chosen by the caller).
struct RcsParams {
  SchmittTriggerParams trigger;  ///< same trigger on all three axes, as the original
  /// Moment of one axis' thrusters when on [N m], body axes (roll, pitch, yaw): the deck's
  /// roll_mom_max 100, pitch_mom_max = yaw_mom_max 200000 (2000 from event 4).
  Eigen::Vector3d max_moment_Nm{100.0, 2.0e5, 2.0e5};
  /// Per axis, the least dead zone the trigger flies with (rad; 0: the trigger's own): the
  /// band sized to the thrusters' minimum impulse bit (MinimumImpulseBand). The hysteresis is
  /// at least half of it.
  Eigen::Vector3d min_band_rad = Eigen::Vector3d::Zero();
};

/// Discrete state of the RCS task: the three latches and their switch counters.
struct RcsState {
  std::array<int, 3> output{0, 0, 0};  ///< roll, pitch, yaw latch outputs in {-1, 0, +1}
  /// Number of output changes per axis since the start (+1 -> -1 counts once), the original's
  /// counter.
  std::array<int64_t, 3> switch_count{0, 0, 0};
  /// The previous tick's errors, for the original's trigger (0 before the first).
  std::array<double, 3> previous_error_rad{0.0, 0.0, 0.0};
};

/// What the RCS task produces, held by the caller until its next tick.
struct RcsOutput {
  Eigen::Vector3d m_B_Nm = Eigen::Vector3d::Zero();  ///< commanded moment, body axes [N m]
  std::array<int, 3> output{0, 0, 0};                ///< latch outputs
};

/// One tick of the RCS task (a discrete task: call it on its own clock, e.g. with the INS
/// update): updates each axis' latch from its switching error error_rad (roll, pitch, yaw
/// [rad], see SwitchingError; pass 0 for an axis not controlled in the current mode) and counts
/// output changes. Output moment = latch output times max_moment_Nm, per axis. No allocation.
RcsOutput RcsUpdate(const RcsParams& p, const Eigen::Vector3d& error_rad, RcsState& state);

/// The thrusters behind the moments as hardware (control.rcs.thrusters; docs/scenarios.md,
/// "RCS thrusters"). Each axis' moment is a couple of two thrusters at arm_m from the axis. The
/// driver holds every firing it starts for at least min_on_time_s (the thruster's minimum
/// impulse bit: a shorter request is stretched to it, a reversal waits for it), and the valves
/// follow the driver valve_delay_s later, opening and closing. The propellant flow of an axis
/// firing is M / (arm Isp g0).
struct RcsThrusterParams {
  /// The longest valve delay, in control ticks, the valves' history holds.
  static constexpr int kMaxDelayTicks = 255;

  bool enabled = false;
  double min_on_time_s = 0.0;
  double valve_delay_s = 0.0;
  double isp_s = 0.0;
  Eigen::Vector3d arm_m = Eigen::Vector3d::Ones();  ///< roll, pitch, yaw couples' arms
};

/// The driver's and the valves' state, per axis.
struct RcsValveState {
  std::array<int, 3> driver{0, 0, 0};             ///< in {-1, 0, +1}: what the driver commands
  std::array<int64_t, 3> driver_on_us{0, 0, 0};   ///< when its firing began
  std::array<int, 3> valve{0, 0, 0};              ///< in {-1, 0, +1}: what the thrusters do
  std::array<int64_t, 3> valve_open_us{0, 0, 0};  ///< when the open valve opened
  /// The driver's last outputs, one per tick, for the delay (a ring).
  std::array<std::array<int8_t, RcsThrusterParams::kMaxDelayTicks + 1>, 3> history{};
  int64_t ticks = 0;  ///< ticks taken so far
};

/// What the valves did at one tick, per axis.
struct RcsValveOutput {
  std::array<int, 3> valve{0, 0, 0};
  std::array<bool, 3> opened{false, false, false};  ///< a pulse began (0 -> +-1 or a reversal)
  /// The length of a pulse that ended at this tick (us; 0: none ended).
  std::array<int64_t, 3> ended_pulse_us{0, 0, 0};
};

/// One control tick at t_us (integer microseconds, so that the minimum on-time is exact) of a
/// task whose period is period_us: the driver takes the trigger's outputs `command`, the valves
/// follow it round(valve_delay / period) ticks later (at most kMaxDelayTicks).
RcsValveOutput RcsValves(const RcsThrusterParams& p, int64_t t_us, int64_t period_us,
                         const std::array<int, 3>& command, RcsValveState& state);

/// The least dead zone (rad) for a trigger with rate lead lead_time_s whose axis gets the
/// angular acceleration accel_radps2 while firing, for thrusters with a minimum on-time: one
/// minimum pulse moves the switching error by lead x accel x min_on_time, and a band narrower
/// than twice that throws the error across the band, so that every pulse is answered by the
/// opposite one (a limit cycle at the control rate). 2 lead accel min_on_time.
double MinimumImpulseBand(double lead_time_s, double accel_radps2, double min_on_time_s);

/// Propellant flow (kg/s) of an axis firing moment_nm with the thrusters of p.
double RcsPropellantFlow(const RcsThrusterParams& p, int axis, double moment_nm);

}  // namespace rocket6::gnc
