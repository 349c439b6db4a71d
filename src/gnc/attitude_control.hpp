// The RCS switching-error laws of the flight phases: from the navigated attitude and rates and
// the phase's command, the error per body axis that the RCS Schmitt triggers (gnc/rcs.hpp) act
// on. Pure functions of their inputs.
#pragma once

#include <Eigen/Core>

#include "core/constants.hpp"
#include "frames/rotations.hpp"

namespace rocket6::gnc {

/// Angle difference wrapped into (-pi, pi] (rad).
double WrapAngle(double a_rad);

/// Small-rotation attitude error: the rotation vector (body axes, rad) that turns the body B into
/// the commanded body C, from T_CB = T_CD T_DB (D: any common reference, here NED). Well defined
/// at every attitude, including the vertical launch attitude where 3-2-1 Euler angles are
/// singular.
Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& T_CD, const Eigen::Matrix3d& T_BD);

/// A limit on the angle between the thrust direction the RCS turns the vehicle to and the
/// air-relative velocity, while the air still matters: the slv2 and slv1 airframes are
/// statically unstable, and a vacuum-optimal steering command tens of degrees off the
/// velocity at stage-2 ignition (q-bar 8-27 kPa) makes the aerodynamic moment exceed the RCS's
/// (docs/deviations.md 34). Guidance's own solution is not changed; only the direction the
/// attitude control flies to is held inside the cone, which falls as q-bar falls.
/// The cone has two tiers: while q-bar >= qbar_high_pa (where the air can overpower the RCS)
/// the angle is at most min(alpha_max, qbar_alpha_max / q-bar); below it, down to the release
/// q-bar, at most alpha_max_low (inside the aero tables, whose coefficients are held beyond
/// their last alpha); below the release q-bar the command is guidance's own.
struct AeroSteeringLimit {
  /// Defaults in the scenario's units (guidance.aero_steering_limit.*).
  static constexpr double kDefaultQbarAlphaMaxKpaDeg = 150.0;
  static constexpr double kDefaultAlphaMaxDeg = 18.0;
  static constexpr double kDefaultAlphaMaxLowDeg = 27.0;

  bool enabled = false;
  /// Largest q-bar x angle above qbar_high_pa (Pa rad).
  double qbar_alpha_max_pa_rad = kDefaultQbarAlphaMaxKpaDeg * 1e3 * core::kDegToRad;
  /// Largest angle above qbar_high_pa.
  double alpha_max_rad = kDefaultAlphaMaxDeg * core::kDegToRad;
  double qbar_high_pa = 1000.0;
  /// Largest angle from release_qbar_pa to qbar_high_pa.
  double alpha_max_low_rad = kDefaultAlphaMaxLowDeg * core::kDegToRad;
  double release_qbar_pa = 100.0;  ///< at and below this q-bar the command is guidance's
};

/// The largest angle (rad) between thrust direction and air-relative velocity the limit
/// allows at dynamic pressure qbar_pa; pi (no limit) at or below the release q-bar or when
/// the limit is off.
double AllowedAeroAngle(const AeroSteeringLimit& limit, double qbar_pa);

/// A continuous bound on the angle between the thrust direction the RCS turns the vehicle to
/// and the air-relative velocity, with a rate limit on the direction itself
/// (guidance.steering_bound; the default of the native scenarios, docs/deviations.md 41). The
/// angle allowed at dynamic pressure q is
///   min(qbar_alpha_max / q, alpha_max * max(1, release_qbar / q)):
/// the structural bound q-bar x alpha while it is the tighter one, the angle itself (inside the
/// aero tables) below, and above release_qbar a bound that grows as 1/q to a half turn (no
/// limit) at q = alpha_max release_qbar / pi: no step anywhere. The commanded direction turns at
/// most slew_rate_max (inertial axes), so that neither a released bound nor a new guidance
/// solution makes the vehicle snap.
struct SteeringBound {
  /// Defaults in the scenario's units (guidance.steering_bound.*).
  static constexpr double kDefaultQbarAlphaMaxKpaDeg = 150.0;
  static constexpr double kDefaultAlphaMaxDeg = 18.0;
  static constexpr double kDefaultReleaseQbarPa = 1000.0;
  static constexpr double kDefaultSlewRateMaxDegps = 5.0;

  bool enabled = false;
  double qbar_alpha_max_pa_rad = kDefaultQbarAlphaMaxKpaDeg * 1e3 * core::kDegToRad;
  double alpha_max_rad = kDefaultAlphaMaxDeg * core::kDegToRad;
  double release_qbar_pa = kDefaultReleaseQbarPa;
  double slew_rate_max_radps = kDefaultSlewRateMaxDegps * core::kDegToRad;
};

/// The largest angle (rad, at most pi) between thrust direction and air-relative velocity the
/// bound allows at dynamic pressure qbar_pa; pi when the bound is off or q-bar is zero.
double AllowedSteeringAngle(const SteeringBound& bound, double qbar_pa);

/// The unit direction from turned toward to by at most max_angle_rad (to itself when closer).
Eigen::Vector3d TurnToward(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                           double max_angle_rad);

/// The unit direction u turned, in the plane of u and v, toward v until the angle between
/// them is at most max_angle_rad; u itself when it is within already or v is zero.
Eigen::Vector3d LimitAngleToward(const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                 double max_angle_rad);

/// Which switching-error law the RCS flies.
enum class RcsErrorLaw {
  kOff,              ///< no error on any axis (the triggers release)
  kAttitudeHold,     ///< all three axes hold the commanded attitude
  kRollHold,         ///< roll holds the commanded roll angle; pitch and yaw zero (the nozzle's)
  kThrustDirection,  ///< pitch and yaw turn body x onto the thrust direction; roll held
};

/// What the laws read. Navigated attitude and rates: control flies on the navigation solution.
struct RcsErrorInputs {
  Eigen::Matrix3d T_BD = Eigen::Matrix3d::Identity();  ///< body wrt NED (navigated)
  Eigen::Vector3d w_BI_B = Eigen::Vector3d::Zero();    ///< body rates (navigated), rad/s
  frames::Euler321 attitude_cmd;                       ///< commanded attitude wrt NED
  /// Commanded thrust direction, body axes, unit vector (kThrustDirection only).
  Eigen::Vector3d u_B = Eigen::Vector3d::UnitX();
  double lead_time_s = 0.0;  ///< rate lead of the switching function (rcs_tau), s
  /// kAttitudeHold as the original: the differences of commanded and actual 3-2-1 Euler
  /// angles per axis (roll, pitch, yaw), unwrapped, instead of the rotation vector
  /// (docs/deviations.md 11). Singular at the vertical.
  bool euler_angle_errors = false;
};

/// RCS switching errors e = attitude error - lead * rate per body axis (rad) of the law.
Eigen::Vector3d RcsSwitchingErrors(RcsErrorLaw law, const RcsErrorInputs& in);
/// kThrustDirection's attitude error without the rate lead (rad, body axes): roll to the
/// commanded roll angle, pitch and yaw the rotation of body x onto in.u_B. RcsSwitchingErrors
/// of the law is this less lead * rate.
Eigen::Vector3d ThrustDirectionError(const RcsErrorInputs& in);

}  // namespace rocket6::gnc
