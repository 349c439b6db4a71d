#include "gnc/rcs.hpp"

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
    const int next =
        p.trigger.rcs_original_trigger
            ? OriginalSchmittTrigger(error_rad[i], state.previous_error_rad[i], p.trigger)
            : SchmittTrigger(state.output[i], error_rad[i], p.trigger);
    state.previous_error_rad[i] = error_rad[i];
    if (next != state.output[i]) ++state.switch_count[i];
    state.output[i] = next;
    out.output[i] = next;
    out.m_B_Nm[i] = next * p.max_moment_Nm[i];
  }
  return out;
}

}  // namespace rocket6::gnc
