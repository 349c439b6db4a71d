// The RCS switching-error laws (gnc/attitude_control.hpp) against hand cases: small rotations
// about one axis, whose rotation vector is the angle about that axis, the roll error wrapped
// across +-pi, and the thrust-direction law for a direction in the body x-z plane. Tolerance
// 1e-12 rad (closed forms; the rotation-vector extraction is exact to a few ulps).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frames/rotations.hpp"
#include "gnc/attitude_control.hpp"

namespace rocket6::gnc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

RcsErrorInputs Level(double lead_s) {
  RcsErrorInputs in;
  in.T_BD = Eigen::Matrix3d::Identity();
  in.w_BI_B = Eigen::Vector3d(0.001, -0.002, 0.003);
  in.lead_time_s = lead_s;
  return in;
}

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], kTol) << "axis " << k;
}

TEST(AttitudeControl, WrapAngleIntoMinusPiPi) {
  EXPECT_NEAR(WrapAngle(2 * kPi - 0.1), -0.1, kTol);
  EXPECT_NEAR(WrapAngle(-2 * kPi + 0.1), 0.1, kTol);
  EXPECT_NEAR(WrapAngle(0.3), 0.3, kTol);
}

TEST(AttitudeControl, AttitudeErrorIsTheRotationVectorFromBodyToCommand) {
  // Commanded yaw 0.01 rad from a body aligned with NED: +0.01 rad about body z.
  const Eigen::Matrix3d T_CD = frames::DcmFromEuler321({0.01, 0.0, 0.0});
  ExpectNear(AttitudeError(T_CD, Eigen::Matrix3d::Identity()), {0.0, 0.0, 0.01});
  // Body pitched up 0.02 rad, command level: -0.02 rad about body y.
  const Eigen::Matrix3d T_BD = frames::DcmFromEuler321({0.0, 0.02, 0.0});
  ExpectNear(AttitudeError(Eigen::Matrix3d::Identity(), T_BD), {0.0, -0.02, 0.0});
}

TEST(AttitudeControl, OffGivesNoError) {
  ExpectNear(RcsSwitchingErrors(RcsErrorLaw::kOff, Level(1.0)), Eigen::Vector3d::Zero());
}

TEST(AttitudeControl, AttitudeHoldIsAttitudeErrorMinusRateLead) {
  RcsErrorInputs in = Level(2.0);
  in.attitude_cmd = {0.01, 0.0, 0.0};
  ExpectNear(RcsSwitchingErrors(RcsErrorLaw::kAttitudeHold, in),
             Eigen::Vector3d(0.0, 0.0, 0.01) - 2.0 * in.w_BI_B);
}

TEST(AttitudeControl, RollHoldActsOnRollOnlyAndWrapsAcrossPi) {
  RcsErrorInputs in = Level(2.0);
  in.T_BD = frames::DcmFromEuler321({0.0, 0.0, -kPi + 0.01});
  in.attitude_cmd = {0.3, 0.2, kPi - 0.01};  // yaw and pitch commands play no part
  const Eigen::Vector3d e = RcsSwitchingErrors(RcsErrorLaw::kRollHold, in);
  EXPECT_NEAR(e.x(), -0.02 - 2.0 * in.w_BI_B.x(), kTol);
  EXPECT_EQ(e.y(), 0.0);
  EXPECT_EQ(e.z(), 0.0);
}

TEST(AttitudeControl, ThrustDirectionTurnsBodyXOntoTheCommand) {
  // u_B = (cos a, 0, sin a): body x turns by -a about body y onto it; roll holds phi = 0.
  const double a = 0.05;
  RcsErrorInputs in = Level(0.5);
  in.u_B = Eigen::Vector3d(std::cos(a), 0.0, std::sin(a));
  ExpectNear(RcsSwitchingErrors(RcsErrorLaw::kThrustDirection, in),
             Eigen::Vector3d(0.0, -a, 0.0) - 0.5 * in.w_BI_B);
  // Along body x: no pitch or yaw error.
  in.u_B = Eigen::Vector3d::UnitX();
  ExpectNear(RcsSwitchingErrors(RcsErrorLaw::kThrustDirection, in), -0.5 * in.w_BI_B);
}

}  // namespace
}  // namespace rocket6::gnc
