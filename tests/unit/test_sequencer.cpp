// ApplyToMode (sim/sequencer.hpp): the one place an event's action changes the flight mode, for
// the initial mode and for events. Exact comparisons: the values are copied, not computed.
#include <gtest/gtest.h>

#include "dynamics/vehicle_model.hpp"
#include "sim/sequencer.hpp"

namespace rocket6::sim {
namespace {

dynamics::VehicleModel TwoStageSlv() {
  dynamics::SlvModel slv;
  slv.params.stages.resize(2);
  slv.params.stages[0].rcs_roll_moment_max_nm = 100.0;
  slv.params.stages[0].rcs_pitch_yaw_moment_max_nm = 2e5;
  slv.params.stages[1].rcs_roll_moment_max_nm = 50.0;
  slv.params.stages[1].rcs_pitch_yaw_moment_max_nm = 2e3;
  return slv;
}

TEST(Sequencer, IgnitionTakesTheStagesRcsLimitsUnlessTheActionSetsThem) {
  const dynamics::VehicleModel v = TwoStageSlv();
  FlightMode m;
  m.burned_out = true;
  m.normal_accel_cmd_mps2 = -3.0;
  EventAction a;
  a.ignite_stage = 2;
  ApplyToMode(a, v, m);
  EXPECT_EQ(m.stage, 1);
  EXPECT_TRUE(m.engine_on);
  EXPECT_FALSE(m.burned_out);
  EXPECT_EQ(m.rcs_roll_moment_max_nm, 50.0);
  EXPECT_EQ(m.rcs_pitch_yaw_moment_max_nm, 2e3);
  EXPECT_EQ(m.normal_accel_cmd_mps2, -3.0);  // not set: kept
  EXPECT_FALSE(m.guidance_on);

  a.rcs_pitch_yaw_moment_max_nm = 7.0;
  ApplyToMode(a, v, m);
  EXPECT_EQ(m.rcs_roll_moment_max_nm, 50.0);
  EXPECT_EQ(m.rcs_pitch_yaw_moment_max_nm, 7.0);
}

TEST(Sequencer, EverySetFieldReachesTheMode) {
  const dynamics::VehicleModel v = dynamics::RigidBodyModel{};
  FlightMode m;
  EventAction a;
  a.control = FlightControl::kRcsThrustDirection;
  a.normal_accel_cmd_mps2 = 1.5;
  a.lateral_accel_cmd_mps2 = -0.5;
  a.attitude_cmd = frames::Euler321{0.1, 0.2, 0.3};
  a.rcs_roll_moment_max_nm = 11.0;
  a.rcs_pitch_yaw_moment_max_nm = 12.0;
  a.rcs_dead_zone_rad = 0.02;
  a.rcs_hysteresis_rad = 0.01;
  a.rcs_lead_time_s = 0.7;
  a.start_guidance = true;
  ApplyToMode(a, v, m);
  EXPECT_EQ(m.control, FlightControl::kRcsThrustDirection);
  EXPECT_EQ(m.normal_accel_cmd_mps2, 1.5);
  EXPECT_EQ(m.lateral_accel_cmd_mps2, -0.5);
  EXPECT_EQ(m.attitude_cmd.psi_rad, 0.1);
  EXPECT_EQ(m.attitude_cmd.theta_rad, 0.2);
  EXPECT_EQ(m.attitude_cmd.phi_rad, 0.3);
  EXPECT_EQ(m.rcs_roll_moment_max_nm, 11.0);
  EXPECT_EQ(m.rcs_pitch_yaw_moment_max_nm, 12.0);
  EXPECT_EQ(m.rcs_trigger.dead_zone_rad, 0.02);
  EXPECT_EQ(m.rcs_trigger.hysteresis_rad, 0.01);
  EXPECT_EQ(m.rcs_lead_time_s, 0.7);
  EXPECT_TRUE(m.guidance_on);
  EXPECT_EQ(m.stage, 0);
  EXPECT_FALSE(m.engine_on);
}

}  // namespace
}  // namespace rocket6::sim
