// The RCS switching-error laws (gnc/attitude_control.hpp) against hand cases: small rotations
// about one axis, whose rotation vector is the angle about that axis, the roll error wrapped
// across +-pi, and the thrust-direction law for a direction in the body x-z plane. Tolerance
// 1e-12 rad (closed forms; the rotation-vector extraction is exact to a few ulps).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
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

TEST(AttitudeControl, WrapAngleIsRemainderBitForBit) {
  // Inside [-pi, pi] WrapAngle returns its argument without remainder's division: the same
  // bits as std::remainder(a, 2 pi) everywhere, the ties at +-pi, the signed zeros and the
  // neighbours of pi included.
  const auto same = [](double a) {
    const double want = std::remainder(a, 2.0 * kPi);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(WrapAngle(a)), std::bit_cast<std::uint64_t>(want)) << a;
  };
  for (const double a : {0.0, -0.0, kPi, -kPi, std::nextafter(kPi, 4.0), std::nextafter(kPi, 0.0),
                         -std::nextafter(kPi, 4.0), 3 * kPi, -3 * kPi, 2 * kPi, 1e300}) {
    same(a);
  }
  std::uint64_t x = 88172645463325252ull;  // xorshift64: angles from -20 to 20 rad
  for (int i = 0; i < 200000; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    same(-20.0 + 40.0 * static_cast<double>(x >> 11) * 0x1p-53);
  }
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

// VehicleSim forms the thrust-direction error once for the RCS (less lead x rate) and the
// nozzle steering (less 0 x rate): both must be RcsSwitchingErrors' values bit for bit, signed
// zeros included (the identity digests depend on it).
TEST(AttitudeControl, ThrustDirectionErrorIsTheLawWithoutItsLeadBitForBit) {
  RcsErrorInputs in = Level(0.35);
  in.T_BD = frames::DcmFromEuler321({.psi_rad = 0.3, .theta_rad = -0.2, .phi_rad = 0.1});
  in.attitude_cmd.phi_rad = 0.07;
  for (const Eigen::Vector3d& u :
       {Eigen::Vector3d(0.99, -0.1, 0.05).normalized(), Eigen::Vector3d(Eigen::Vector3d::UnitX()),
        Eigen::Vector3d(0.6, 0.0, -0.8)}) {
    in.u_B = u;
    const Eigen::Vector3d base = ThrustDirectionError(in);
    const Eigen::Vector3d with_lead = RcsSwitchingErrors(RcsErrorLaw::kThrustDirection, in);
    RcsErrorInputs no_lead = in;
    no_lead.lead_time_s = 0.0;
    const Eigen::Vector3d without = RcsSwitchingErrors(RcsErrorLaw::kThrustDirection, no_lead);
    const Eigen::Vector3d a = base - in.lead_time_s * in.w_BI_B;
    const Eigen::Vector3d b = base - 0.0 * in.w_BI_B;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::bit_cast<uint64_t>(a[k]), std::bit_cast<uint64_t>(with_lead[k])) << k;
      EXPECT_EQ(std::bit_cast<uint64_t>(b[k]), std::bit_cast<uint64_t>(without[k])) << k;
    }
  }
}

// The cone about the air-relative velocity: a direction outside it is turned, in the plane of
// the two, onto its edge (closed form: angle(result, v) = limit, result in span(u, v), unit);
// one inside is left alone.
TEST(AeroSteeringLimit, TurnsADirectionOntoTheConeInTheirPlane) {
  const double deg = std::numbers::pi / 180.0;
  const Eigen::Vector3d v(200.0, 30.0, -40.0);
  const Eigen::Vector3d u = Eigen::Vector3d(0.2, -1.0, 0.7).normalized();
  const Eigen::Vector3d r = LimitAngleToward(u, v, 15.0 * deg);
  EXPECT_NEAR(r.norm(), 1.0, 1e-15);
  EXPECT_NEAR(std::acos(r.dot(v.normalized())), 15.0 * deg, 1e-12);
  EXPECT_NEAR(r.dot(u.cross(v).normalized()), 0.0, 1e-15);  // in the plane of u and v
  EXPECT_GT(r.dot(u), v.normalized().dot(u));               // on u's side of v
  const Eigen::Vector3d inside = (v.normalized() + 0.1 * Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_EQ(LimitAngleToward(inside, v, 15.0 * deg), inside);
  // Opposite to v: any edge of the cone.
  const Eigen::Vector3d back = LimitAngleToward(-v.normalized(), v, 15.0 * deg);
  EXPECT_NEAR(std::acos(back.dot(v.normalized())), 15.0 * deg, 1e-12);
  EXPECT_EQ(LimitAngleToward(u, Eigen::Vector3d::Zero(), 15.0 * deg), u);  // no air speed
}

TEST(AeroSteeringLimit, AllowedAngleByDynamicPressure) {
  const double deg = std::numbers::pi / 180.0;
  AeroSteeringLimit l;
  EXPECT_EQ(AllowedAeroAngle(l, 5e4), std::numbers::pi);  // off
  l.enabled = true;
  l.qbar_alpha_max_pa_rad = 150e3 * deg;
  l.alpha_max_rad = 18.0 * deg;
  l.qbar_high_pa = 1000.0;
  l.alpha_max_low_rad = 27.0 * deg;
  l.release_qbar_pa = 100.0;
  EXPECT_DOUBLE_EQ(AllowedAeroAngle(l, 30e3), 5.0 * deg);    // 150 kPa deg / 30 kPa
  EXPECT_DOUBLE_EQ(AllowedAeroAngle(l, 5e3), 18.0 * deg);    // the angle limit
  EXPECT_DOUBLE_EQ(AllowedAeroAngle(l, 999.0), 27.0 * deg);  // the low tier
  EXPECT_EQ(AllowedAeroAngle(l, 100.0), std::numbers::pi);   // released
}

}  // namespace
}  // namespace rocket6::gnc
