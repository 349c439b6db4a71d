#pragma once

#include <Eigen/Core>

#include "core/constants.hpp"
#include "vehicle/airframe_derivatives.hpp"

namespace rocket6::gnc {

/// Acceleration autopilot settings (the original's deck names in brackets).
struct AccelAutopilotParams {
  double zeta_pitch = 1.0;         ///< closed-loop damping [zaclp]
  double zeta_yaw = 1.0;           ///< [zacly]
  double freq_factor_pitch = 0.5;  ///< closed-loop frequency factor [factwaclp]
  double freq_factor_yaw = 0.5;    ///< [factwacly]
  double gain_pitch = 0.0;         ///< feed-forward gain [gainp]
  double gain_yaw = 0.0;           ///< [gainy]
  /// Default of delta_limit_rad in the scenario's unit (control.autopilot.delta_limit_deg).
  static constexpr double kDefaultDeltaLimitDeg = 10.0;
  /// Nozzle command limit [delimx, drlimx].
  double delta_limit_rad = kDefaultDeltaLimitDeg * core::kDegToRad;
  /// The original's yaw gain k1 with dnb/V where the pitch law has dla/V (docs/deviations.md 9).
  bool yaw_gain_dnb = false;
};

/// Integrator states of the two loops.
struct AccelAutopilotState {
  double z_pitch = 0.0;
  double z_yaw = 0.0;
};

struct AccelAutopilotOutput {
  double delta_pitch_rad = 0.0;         ///< nozzle pitch command (eta_c)
  double delta_yaw_rad = 0.0;           ///< nozzle yaw command (zeta_c)
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  ///< pitch gains, for diagnostics
};

/// One cycle of the pitch and yaw acceleration autopilots (pole placement, Zipfel sec. 10.2;
/// MODELS.md 10.13). Commands: normal (body -z) acceleration an_cmd and lateral (body +y)
/// acceleration al_cmd, m/s^2, limited to +-load_limit. f_sp_B: specific force; w_B: body
/// rates; speed: speed wrt Earth; h_s: the task period. Updates the integrators in state.
AccelAutopilotOutput AccelAutopilotStep(const AccelAutopilotParams& p,
                                        const vehicle::AirframeDerivatives& d, double qbar_pa,
                                        double speed_mps, const Eigen::Vector3d& f_sp_B,
                                        const Eigen::Vector3d& w_B, double an_cmd_mps2,
                                        double al_cmd_mps2, double h_s, AccelAutopilotState& state);

}  // namespace rocket6::gnc
