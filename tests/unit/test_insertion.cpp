// The guided insertion against its goals: the paper's test case (no system errors) and three
// further targets, each within |dr| <= 0.2 m, |dv| <= 0.05 m/s, |dgamma| <= 0.003 deg, and the
// step convergence of the nominal case. The reference is the target itself: the errors are
// the achieved radius, inertial speed and inertial flight path angle at cut-off, computed
// from the state, against what guidance was asked for.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6 {
namespace {

const char* kIdeal = ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml";

constexpr double kGoalRadiusM = 0.2;
constexpr double kGoalSpeedMps = 0.05;
constexpr double kGoalAngleDeg = 0.003;

sim::Insertion Fly(const std::vector<std::string>& sets) {
  const scenario::LoadedScenario l = scenario::LoadScenario(kIdeal, sets);
  sim::VehicleSim sim(l.scenario, nullptr);
  sim.RunToEnd();
  EXPECT_EQ(sim.status(), sim::RunStatus::kCompleted);
  if (!sim.insertion()) {
    ADD_FAILURE() << "no cut-off";
    return {};
  }
  const sim::Insertion in = *sim.insertion();
  // The reported errors are the target minus the state at cut-off.
  const auto& target = l.scenario.guidance.ltg.target;
  EXPECT_NEAR(in.radius_error_m, target.radius_m - in.radius_m, 1e-9);
  EXPECT_NEAR(in.speed_error_mps, target.speed_mps - in.inertial_speed_mps, 1e-9);
  return in;
}

void ExpectGoal(const sim::Insertion& in) {
  EXPECT_LE(std::abs(in.radius_error_m), kGoalRadiusM);
  EXPECT_LE(std::abs(in.speed_error_mps), kGoalSpeedMps);
  EXPECT_LE(std::abs(in.flight_path_angle_error_deg), kGoalAngleDeg);
}

TEST(Insertion, PaperTestCaseMeetsTheGoalWithBecoNear182s) {
  const sim::Insertion in = Fly({});
  ExpectGoal(in);
  // The original: BECO 182.66 s (this kind of machine), the paper 182.26 s.
  EXPECT_NEAR(in.time_s, 182.5, 1.0);
  EXPECT_GT(in.fuel_remaining_kg, 0.0);
}

TEST(Insertion, HalvingTheStepChangesEachErrorByLessThanTheGoal) {
  const sim::Insertion a = Fly({});
  const sim::Insertion b = Fly({"simulation.step_s=0.0005"});
  EXPECT_LT(std::abs(a.radius_error_m - b.radius_error_m), kGoalRadiusM);
  EXPECT_LT(std::abs(a.speed_error_mps - b.speed_error_mps), kGoalSpeedMps);
  EXPECT_LT(std::abs(a.flight_path_angle_error_deg - b.flight_path_angle_error_deg), kGoalAngleDeg);
  EXPECT_NEAR(a.time_s, b.time_s, 0.01);
}

// A higher, slower, steeper target.
TEST(Insertion, HigherSteeperTarget) {
  ExpectGoal(Fly({"guidance.target.radius_m=6500000", "guidance.target.inertial_speed_mps=6550",
                  "guidance.target.flight_path_angle_deg=2"}));
}

// Horizontal insertion at a higher radius.
TEST(Insertion, HorizontalInsertion) {
  ExpectGoal(Fly({"guidance.target.radius_m=6480000", "guidance.target.flight_path_angle_deg=0"}));
}

// Another launch site and azimuth: Cape Canaveral due east, where the Earth's rotation helps,
// to a faster target.
TEST(Insertion, CapeCanaveralEastward) {
  const sim::Insertion in =
      Fly({"initial.lat_deg=28.5", "initial.lon_deg=-80.6", "initial.psi_deg=90",
           "flight.attitude_cmd_deg=[90, 80, 0]", "guidance.target.radius_m=6500000",
           "guidance.target.inertial_speed_mps=7000", "guidance.target.flight_path_angle_deg=0.5"});
  ExpectGoal(in);
  // Launched due east from 28.5 deg N, the orbit's inclination is the launch latitude.
  EXPECT_NEAR(in.inclination_deg, 28.5, 0.2);
}

}  // namespace
}  // namespace rocket6
