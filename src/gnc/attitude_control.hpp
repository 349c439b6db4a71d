// The RCS switching-error laws of the flight phases: from the navigated attitude and rates and
// the phase's command, the error per body axis that the RCS Schmitt triggers (gnc/rcs.hpp) act
// on. Pure functions of their inputs.
#pragma once

#include <Eigen/Core>

#include "frames/rotations.hpp"

namespace rocket6::gnc {

/// Angle difference wrapped into (-pi, pi] (rad).
double WrapAngle(double a_rad);

/// Small-rotation attitude error: the rotation vector (body axes, rad) that turns the body B into
/// the commanded body C, from T_CB = T_CD T_DB (D: any common reference, here NED). Well defined
/// at every attitude, including the vertical launch attitude where 3-2-1 Euler angles are
/// singular.
Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& T_CD, const Eigen::Matrix3d& T_BD);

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
};

/// RCS switching errors e = attitude error - lead * rate per body axis (rad) of the law.
Eigen::Vector3d RcsSwitchingErrors(RcsErrorLaw law, const RcsErrorInputs& in);

}  // namespace rocket6::gnc
