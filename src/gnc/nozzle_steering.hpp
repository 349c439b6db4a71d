// Attitude control by the nozzle: while a stage's motor burns, its thrust vector control turns
// the vehicle to the attitude (or thrust direction) the flight phase commands, in pitch and yaw;
// the RCS keeps roll (docs/scenarios.md, "Nozzle steering"). The law is a PID on the attitude
// error in each of the two axes: the angular acceleration wanted,
//   a = wn^2 (e + (1/Ti) integral e dt) - 2 zeta wn (w - w_c),
// becomes the moment J a less the aerodynamic moment M_a the air data and the aero tables give
// (the unstable airframe's, which a PID alone follows 0.5 deg behind at stage 2's ignition:
// 46 kN m against J wn^2 = 5.2 MN m per rad), and the moment the deflection delta whose thrust
// T at the arm l gives it: -T l sin(delta) (the SLV's sign, vehicle::NozzleLoads). The integral
// takes out a steady moment (a misaligned thrust line, an off-axis centre of mass, a trim the air
// asks for); it holds while the nozzle is at its limit (anti-windup). w_c is the rate at which the
// commanded direction turns, where the caller has one that is smooth (guidance's slewed direction;
// not the kick, whose rate steps at its start): without it a turning command is followed 2 zeta /
// wn behind, which at stage 2's ignition, q-bar 60 kPa and 5 deg/s, is 0.7 deg of angle of attack
// more than the steering bound allows. Pure, no allocation.
#pragma once

#include <Eigen/Core>

namespace rocket6::gnc {

struct NozzleSteeringParams {
  /// Defaults (control.nozzle_steering.*; docs/scenarios.md gives the reasons).
  static constexpr double kDefaultBandwidthRadps = 10.0;
  static constexpr double kDefaultDamping = 0.7;
  static constexpr double kDefaultIntegralTimeS = 5.0;

  bool enabled = false;
  double bandwidth_radps = kDefaultBandwidthRadps;  ///< wn
  double damping = kDefaultDamping;                 ///< zeta
  double integral_time_s = kDefaultIntegralTimeS;   ///< Ti (> 0)
};

/// The integrators of the pitch and yaw axes (rad s).
struct NozzleSteeringState {
  double integral_pitch_rad_s = 0.0;
  double integral_yaw_rad_s = 0.0;
};

struct NozzleSteeringInputs {
  /// The rotation (body axes, rad) that turns the body onto the commanded attitude; only its
  /// y (pitch) and z (yaw) components are used.
  Eigen::Vector3d error_B_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_BI_B_radps = Eigen::Vector3d::Zero();  ///< body rates (navigated)
  /// The rate at which the commanded direction turns, body axes (rad/s; zero: none fed forward).
  Eigen::Vector3d w_cmd_B_radps = Eigen::Vector3d::Zero();
  /// The aerodynamic moment about the centre of mass, body axes (N m), cancelled.
  Eigen::Vector3d m_aero_B_Nm = Eigen::Vector3d::Zero();
  double thrust_n = 0.0;        ///< the motor's thrust (> 0)
  double arm_m = 0.0;           ///< nozzle behind the centre of mass (> 0)
  double trans_moi_kgm2 = 0.0;  ///< pitch and yaw moment of inertia
  double limit_rad = 0.0;       ///< the nozzle's deflection limit
  double period_s = 0.0;        ///< the control task's period
};

struct NozzleSteeringOutput {
  double eta_cmd_rad = 0.0;   ///< nozzle pitch deflection commanded
  double zeta_cmd_rad = 0.0;  ///< nozzle yaw deflection commanded
};

/// One control tick: the two deflection commands, each inside +-limit_rad; updates the
/// integrators (not while the axis' command is at its limit).
NozzleSteeringOutput NozzleSteeringStep(const NozzleSteeringParams& p,
                                        const NozzleSteeringInputs& in, NozzleSteeringState& s);

}  // namespace rocket6::gnc
