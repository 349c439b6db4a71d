#include "gnc/attitude_control.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace rocket6::gnc {

double WrapAngle(double a_rad) {
  // Within [-pi, pi] remainder's quotient a / 2 pi rounds to 0 (a tie, at +-pi, to the even 0):
  // it returns a itself, which is returned here without the division.
  if (std::abs(a_rad) <= core::kPi) return a_rad;
  return std::remainder(a_rad, 2.0 * core::kPi);
}

Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& T_CD, const Eigen::Matrix3d& T_BD) {
  const Eigen::Matrix3d T_CB = T_CD * T_BD.transpose();
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(T_CB.transpose()));
  return aa.angle() * aa.axis();
}

double AllowedAeroAngle(const AeroSteeringLimit& limit, double qbar_pa) {
  if (!limit.enabled || qbar_pa <= limit.release_qbar_pa) return core::kPi;
  if (qbar_pa < limit.qbar_high_pa) return limit.alpha_max_low_rad;
  return std::min(limit.alpha_max_rad, limit.qbar_alpha_max_pa_rad / qbar_pa);
}

double AllowedSteeringAngle(const SteeringBound& bound, double qbar_pa) {
  if (!bound.enabled || !(qbar_pa > 0.0)) return core::kPi;
  const double angle =
      std::min(bound.qbar_alpha_max_pa_rad / qbar_pa,
               bound.alpha_max_rad * std::max(1.0, bound.release_qbar_pa / qbar_pa));
  return std::min(angle, core::kPi);
}

Eigen::Vector3d TurnToward(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                           double max_angle_rad) {
  const double angle = std::atan2(from.cross(to).norm(), from.dot(to));
  if (angle <= max_angle_rad) return to;
  // The unit normal to `from` in the plane of the two, toward `to` (any normal when opposite).
  Eigen::Vector3d n = to - from.dot(to) * from;
  if (!(n.norm() > 1e-12)) n = from.unitOrthogonal();
  n.normalize();
  return std::cos(max_angle_rad) * from + std::sin(max_angle_rad) * n;
}

Eigen::Vector3d LimitAngleToward(const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                 double max_angle_rad) {
  const double v_norm = v.norm();
  if (!(v_norm > 0.0) || max_angle_rad >= core::kPi) return u;
  // From v's direction toward u by at most the angle: u itself when it is within.
  return TurnToward(v / v_norm, u, max_angle_rad);
}

Eigen::Vector3d ThrustDirectionError(const RcsErrorInputs& in) {
  // Pitch and yaw: the rotation that turns body x onto the commanded thrust direction; roll:
  // the commanded roll angle.
  const Eigen::Vector3d& u_B = in.u_B;
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitX().cross(u_B);
  const double sin_angle = axis.norm();  // (normalized() divides by this same square root)
  const double angle = std::atan2(sin_angle, u_B.x());
  const Eigen::Vector3d rot =
      sin_angle > 0.0 ? Eigen::Vector3d(axis / sin_angle * angle) : Eigen::Vector3d::Zero();
  return {WrapAngle(in.attitude_cmd.phi_rad - frames::RollFromDcm(in.T_BD)), rot.y(), rot.z()};
}

Eigen::Vector3d RcsSwitchingErrors(RcsErrorLaw law, const RcsErrorInputs& in) {
  const double lead = in.lead_time_s;
  const Eigen::Vector3d& w = in.w_BI_B;
  const Eigen::Matrix3d& T_BD = in.T_BD;
  Eigen::Vector3d err = Eigen::Vector3d::Zero();
  switch (law) {
    case RcsErrorLaw::kOff:
      break;
    case RcsErrorLaw::kAttitudeHold:
      if (in.euler_angle_errors) {
        const frames::Euler321 e = frames::Euler321FromDcm(T_BD);
        err = Eigen::Vector3d(in.attitude_cmd.phi_rad - e.phi_rad,
                              in.attitude_cmd.theta_rad - e.theta_rad,
                              in.attitude_cmd.psi_rad - e.psi_rad) -
              lead * w;
      } else {
        err = AttitudeError(frames::DcmFromEuler321(in.attitude_cmd), T_BD) - lead * w;
      }
      break;
    case RcsErrorLaw::kRollHold:
      err.x() = WrapAngle(in.attitude_cmd.phi_rad - frames::RollFromDcm(T_BD)) - lead * w.x();
      break;
    case RcsErrorLaw::kThrustDirection:
      // The rate lead acts on the body rate, as the original's: a lead on the rate relative to
      // the turning command was tried and gave larger insertion errors (docs/deviations.md).
      err = ThrustDirectionError(in) - lead * w;
      break;
  }
  return err;
}

}  // namespace rocket6::gnc
