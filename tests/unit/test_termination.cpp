// Thrust termination (vehicle.stages[].termination_*, guidance.cutoff_lead_s; docs/scenarios.md,
// "Thrust termination") against closed forms: after the cut-off the motor's thrust and flow decay
// as s exp(-t / tau), so the fuel the tail-off burns is s mdot tau (1 - e^-10) by the end of the
// decay and its residual velocity is s F tau / m; guidance that cuts off tau early puts the
// ideal insertion back inside the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dynamics/vehicle_model.hpp"
#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6 {
namespace {

const char* kIdeal = ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml";
// The ideal ascent's designed kick, given: these flights need no design of their own.
const char* kKick = "control.gravity_turn.kick_pitch_deg=62.21359549995795";

bool HasEvent(const sim::VehicleSim& s, const std::string& name) {
  for (const auto& e : s.events()) {
    if (e.name == name) return true;
  }
  return false;
}

double EventTime(const sim::VehicleSim& s, const std::string& name) {
  for (const auto& e : s.events()) {
    if (e.name == name) return e.time_s;
  }
  return NAN;
}

TEST(Termination, TheTailOffBurnsItsShareOfTheFlow) {
  constexpr double kTau = 0.03, kScale = 0.8;
  const scenario::LoadedScenario l = scenario::LoadScenario(
      kIdeal, testing_support::FastUnderSanitizers(
                  {kKick, "vehicle.stages[2].termination_time_constant_s=0.03",
                   "vehicle.stages[2].termination_impulse_scale=0.8", "guidance.cutoff_lead_s=0"}));
  sim::VehicleSim s(l.scenario, nullptr);
  const auto& vehicle = l.scenario.plant.vehicle;
  // Step to the cut-off, keeping the state at the end of the last step before it (the flow is
  // constant up to the cut-off, so the fuel at the cut-off follows exactly).
  double t_before = 0.0, fuel_before = 0.0, axial_before_mps2 = 0.0;
  while (!s.Done() && !HasEvent(s, "beco")) {
    t_before = s.time().Seconds();
    fuel_before = dynamics::FuelExpendedKg(vehicle, s.state());
    axial_before_mps2 = s.Observe().axial_g * 9.80665;
    s.Step();
  }
  ASSERT_TRUE(HasEvent(s, "beco"));
  const double t_cut = EventTime(s, "beco");
  const double flow = std::get<dynamics::SlvModel>(vehicle).params.stages[2].fuel_flow_kgps;
  const double fuel_at_cut = fuel_before + flow * (t_cut - t_before);
  while (!s.Done() && !HasEvent(s, "thrust_decayed")) s.Step();
  ASSERT_TRUE(HasEvent(s, "thrust_decayed"));
  EXPECT_NEAR(EventTime(s, "thrust_decayed") - t_cut, sim::VehicleSim::kTailOffTimeConstants * kTau,
              1e-9);
  const double burned = dynamics::FuelExpendedKg(vehicle, s.state()) - fuel_at_cut;
  const double expected = kScale * flow * kTau * (1.0 - std::exp(-10.0));
  // The integrator's error on the decay: 1 ms RK4 steps (5 ms Heun under the sanitizers) of a
  // 30 ms exponential.
  EXPECT_NEAR(burned, expected, (testing_support::Sanitized() ? 5e-3 : 1e-5) * expected);
  s.RunToEnd();
  ASSERT_TRUE(s.insertion());
  // Guidance cut off at its time to go, so the residual overshoots the speed by s F tau / m,
  // the acceleration at cut-off times s tau (gravity's share along the path over the 0.3 s is
  // 1 % of it).
  const double residual_mps = kScale * axial_before_mps2 * kTau;
  EXPECT_NEAR(-s.insertion()->speed_error_mps, residual_mps, 0.05 * residual_mps);
  EXPECT_GT(residual_mps, 1.0);
}

TEST(Termination, GuidanceAnticipatesTheNominalResidual) {
  // The native scenario as shipped: stage 3's 0.03 s termination and guidance's 0.03 s lead.
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({kKick}));
  ASSERT_EQ(l.scenario.guidance.cutoff_lead_s, 0.03);
  sim::VehicleSim s(l.scenario, nullptr);
  s.RunToEnd();
  ASSERT_TRUE(s.insertion());
  ASSERT_TRUE(HasEvent(s, "thrust_decayed"));
  const auto& in = *s.insertion();
  // The goal of issues 29 and 30.
  EXPECT_LE(std::abs(in.radius_error_m), 0.2);
  EXPECT_LE(std::abs(in.speed_error_mps), 0.05);
  EXPECT_LE(std::abs(in.flight_path_angle_error_deg), 0.003);
  // The insertion is the coasting trajectory's state at the cut-off plus the lead.
  EXPECT_NEAR(in.time_s, EventTime(s, "beco") + 0.03, 1e-9);
}

}  // namespace
}  // namespace rocket6
