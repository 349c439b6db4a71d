// Second-order actuator with position and rate limits (the original's TVC nozzle dynamics,
// MODELS.md 10.14; the same law serves fin actuators, 10.16).
#pragma once

#include "core/constants.hpp"

namespace rocket6::vehicle {

/// One actuator axis. Deck values of the SLV nozzle: wntvc 100 rad/s, zettvc 0.7,
/// tvclimx 10 deg, dtvclimx 200 deg/s.
struct ActuatorParams {
  /// Defaults of the limits in the scenario's units (vehicle.tvc.limit_deg, rate_limit_degps).
  static constexpr double kDefaultPositionLimitDeg = 10.0;
  static constexpr double kDefaultRateLimitDegps = 200.0;

  double natural_frequency_radps = 100.0;  ///< omega_n [rad/s] (> 0)
  double damping = 0.7;                    ///< zeta [-] (>= 0)
  double position_limit_rad = kDefaultPositionLimitDeg * core::kDegToRad;  ///< |x| <= this (> 0)
  double rate_limit_radps = kDefaultRateLimitDegps * core::kDegToRad;      ///< |x'| <= this (> 0)
};

/// Continuous state of one axis, carried by the plant integrator.
struct ActuatorState {
  double position_rad = 0.0;  ///< deflection x [rad]
  double rate_radps = 0.0;    ///< x' [rad/s]
};

/// Time derivative of the state (fields hold d position/dt [rad/s] and d rate/dt [rad/s^2]):
///   d x/dt  = clamp(x', -rate_limit, rate_limit),
///   d x'/dt = omega_n^2 (x_c - x) - 2 zeta omega_n x',
/// x_c = command_rad (held over the integrator step). Pure, no allocation; continuous in the
/// state except at the rate limit. The position limit is not in here (see Project).
ActuatorState Derivative(const ActuatorState& s, double command_rad, const ActuatorParams& p);

/// Projection onto the admissible set, applied between integrator steps (and to the initial
/// state): |x| > limit -> x = +-limit, and a rate still pointing out of the limit is zeroed (the
/// hard stop); then x' is clamped to +-rate_limit.
/// Why between steps and not in Derivative: the original clamps its saved states before each
/// integration (MODELS.md 10.14). A derivative cannot hold a position at a stop without a
/// discontinuous right-hand side (which costs RK4 its order inside the step and would be a mode
/// switch in the derivative); a projection after each step, like the quaternion
/// renormalisation, keeps the derivative smooth and the limits exact at every step boundary.
ActuatorState Project(const ActuatorState& s, const ActuatorParams& p);

}  // namespace rocket6::vehicle
