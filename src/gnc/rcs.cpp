#include "gnc/rcs.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace rocket6::gnc {

double SchmittOnThreshold(const SchmittTriggerParams& p) {
  return 0.5 * (p.dead_zone_rad + p.hysteresis_rad);
}

double SchmittOffThreshold(const SchmittTriggerParams& p) {
  return 0.5 * (p.dead_zone_rad - p.hysteresis_rad);
}

int SchmittTrigger(int previous_output, double error_rad, const SchmittTriggerParams& p) {
  ROCKET6_CHECK(p.hysteresis_rad >= 0.0 && p.hysteresis_rad <= p.dead_zone_rad);
  const double on = SchmittOnThreshold(p);
  const double off = SchmittOffThreshold(p);
  if (error_rad > on) return 1;
  if (error_rad < -on) return -1;
  // Inside the on thresholds: an active output holds until the error falls inside e_off.
  if (previous_output > 0 && error_rad >= off) return 1;
  if (previous_output < 0 && error_rad <= -off) return -1;
  return 0;
}

int OriginalSchmittTrigger(double error_rad, double previous_error_rad,
                           const SchmittTriggerParams& p) {
  const auto sign = [](double x) { return x < 0.0 ? -1 : 1; };
  const int trend = sign(error_rad - previous_error_rad);
  const int side = sign(previous_error_rad);
  const double trigger = 0.5 * (p.dead_zone_rad * side + p.hysteresis_rad * trend);
  if (side == 1 && previous_error_rad >= trigger) return 1;
  if (side == -1 && previous_error_rad <= trigger) return -1;
  return 0;
}

double SwitchingError(double command_rad, double angle_rad, double rate_radps, double lead_time_s) {
  return command_rad - (lead_time_s * rate_radps + angle_rad);
}

RcsOutput RcsUpdate(const RcsParams& p, const Eigen::Vector3d& error_rad, RcsState& state) {
  RcsOutput out;
  for (int i = 0; i < 3; ++i) {
    SchmittTriggerParams trigger = p.trigger;
    if (p.min_band_rad[i] > trigger.dead_zone_rad) {
      trigger.dead_zone_rad = p.min_band_rad[i];
      trigger.hysteresis_rad = std::max(trigger.hysteresis_rad, 0.5 * p.min_band_rad[i]);
    }
    const int next =
        trigger.rcs_original_trigger
            ? OriginalSchmittTrigger(error_rad[i], state.previous_error_rad[i], trigger)
            : SchmittTrigger(state.output[i], error_rad[i], trigger);
    state.previous_error_rad[i] = error_rad[i];
    if (next != state.output[i]) ++state.switch_count[i];
    state.output[i] = next;
    out.output[i] = next;
    out.m_B_Nm[i] = next * p.max_moment_Nm[i];
  }
  return out;
}

RcsValveOutput RcsValves(const RcsThrusterParams& p, int64_t t_us, int64_t period_us,
                         const std::array<int, 3>& command, RcsValveState& state) {
  RcsValveOutput out;
  const auto min_on_us = static_cast<int64_t>(std::llround(p.min_on_time_s * 1e6));
  const int64_t delay_ticks =
      std::min<int64_t>(std::llround(p.valve_delay_s * 1e6 / static_cast<double>(period_us)),
                        RcsThrusterParams::kMaxDelayTicks);
  constexpr int64_t kRing = RcsThrusterParams::kMaxDelayTicks + 1;
  for (int i = 0; i < 3; ++i) {
    // The driver: a firing, once begun, lasts its minimum on-time whatever is asked meanwhile.
    int& d = state.driver[i];
    const bool held = d != 0 && t_us - state.driver_on_us[i] < min_on_us;
    if (!held && command[i] != d) {
      d = command[i];
      if (d != 0) state.driver_on_us[i] = t_us;
    }
    state.history[i][static_cast<std::size_t>(state.ticks % kRing)] = static_cast<int8_t>(d);
    // The valves: the driver delay_ticks ago (closed before the first command reaches them).
    const int v =
        state.ticks >= delay_ticks
            ? state.history[i][static_cast<std::size_t>((state.ticks - delay_ticks) % kRing)]
            : 0;
    if (v != state.valve[i]) {
      if (state.valve[i] != 0) out.ended_pulse_us[i] = t_us - state.valve_open_us[i];
      if (v != 0) {
        state.valve_open_us[i] = t_us;
        out.opened[i] = true;
      }
      state.valve[i] = v;
    }
    out.valve[i] = v;
  }
  ++state.ticks;
  return out;
}

double MinimumImpulseBand(double lead_time_s, double accel_radps2, double min_on_time_s) {
  return 2.0 * lead_time_s * accel_radps2 * min_on_time_s;
}

double RcsPropellantFlow(const RcsThrusterParams& p, int axis, double moment_nm) {
  return std::abs(moment_nm) / (p.arm_m[axis] * p.isp_s * core::kG0);
}

}  // namespace rocket6::gnc
