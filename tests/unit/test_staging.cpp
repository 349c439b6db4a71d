// Staging and thrust curves (issue 30; docs/scenarios.md "Motor performance", "Thrust curves",
// "Separation"; docs/ascent.md "Pad clearance") against closed forms and conservation laws: a
// nozzle's thrust F = Isp_vac g0 mdot - p Ae; a curve's propellant, by quadrature, is the fuel;
// a stage's vacuum impulse over its burn is Isp_vac g0 x its fuel whatever the curve's shape; a
// separated stage's successor coasts at its own gross mass; the pad is cleared where a vertical
// rise at the lift-off acceleration reaches the tower's height.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dynamics/vehicle_model.hpp"
#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"
#include "vehicle/slv.hpp"

namespace rocket6 {
namespace {

const char* kIdeal = ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml";
// A kick given: these flights need no design of their own.
const char* kKick = "control.gravity_turn.kick_pitch_deg=61.2";

// The time of the event of that name, or of the one the sequence entry of that name stands for.
double EventTime(const sim::VehicleSim& s, const std::string& name) {
  for (const auto& e : s.events()) {
    if (e.name == name || e.sequence == name) return e.time_s;
  }
  return NAN;
}

void StepTo(sim::VehicleSim& s, const std::string& event) {
  while (!s.Done() && std::isnan(EventTime(s, event))) s.Step();
}

vehicle::StageParams Motor() {
  vehicle::StageParams p;
  p.gross_mass_kg = 10000.0;
  p.fuel_mass_kg = 1000.0;
  p.fuel_flow_kgps = 100.0;
  p.isp_vacuum_s = 280.0;
  p.nozzle_exit_area_m2 = 0.5;
  return p;
}

TEST(MotorPerformance, AFiniteExitLosesPressureTimesAreaOfTheVacuumThrust) {
  const vehicle::StageParams p = Motor();
  const double p0 = 101325.0, vacuum_n = 280.0 * core::kG0 * 100.0;
  EXPECT_DOUBLE_EQ(vehicle::StageThrust(p, 0.0, p0), vacuum_n);
  EXPECT_DOUBLE_EQ(vehicle::StageThrust(p, p0, p0), vacuum_n - p0 * 0.5);
  EXPECT_DOUBLE_EQ(vehicle::VacuumIsp(p, p0), 280.0);
  // The same nozzle given by its sea-level Isp: the deck's formula gives the same thrusts.
  vehicle::StageParams sea = p;
  sea.isp_vacuum_s.reset();
  sea.isp_s = 280.0 - p0 * 0.5 / (core::kG0 * 100.0);
  EXPECT_NEAR(vehicle::StageThrust(sea, 0.0, p0), vacuum_n, 1e-9 * vacuum_n);
  EXPECT_NEAR(vehicle::StageThrust(sea, p0, p0), vacuum_n - p0 * 0.5, 1e-9 * vacuum_n);
  EXPECT_NEAR(vehicle::VacuumIsp(sea, p0), 280.0, 1e-12);
  // At a fraction of the flow the momentum thrust scales, the pressure term does not, and a
  // nozzle with no flow gives no (negative) thrust.
  EXPECT_DOUBLE_EQ(vehicle::StageThrust(p, 2e4, p0, 0.5), 0.5 * vacuum_n - 2e4 * 0.5);
  EXPECT_EQ(vehicle::StageThrust(p, p0, p0, 0.0), 0.0);
}

TEST(ThrustCurve, ItsPropellantIsTheFuelAndItEndsAtItsLastPoint) {
  vehicle::StageParams p = Motor();
  p.fuel_mass_kg = 100.0;
  p.fuel_flow_kgps = 10.0;
  // A 1 s rise, a flat 8 s and a 1 s tail-off: an integral of 9 fraction-seconds against the
  // fuel's 10 s at full flow, so the curve is stretched by 10/9.
  p.thrust_curve_time_s = {0.0, 1.0, 9.0, 10.0};
  p.thrust_curve_fraction = {0.0, 1.0, 1.0, 0.0};
  EXPECT_NEAR(p.ThrustCurveTimeScale(), 10.0 / 9.0, 1e-15);
  EXPECT_NEAR(p.BurnTime(), 100.0 / 9.0, 1e-12);
  EXPECT_NEAR(p.ThrustFraction(0.5 * 10.0 / 9.0), 0.5, 1e-12);
  EXPECT_NEAR(p.ThrustFraction(5.0), 1.0, 1e-15);
  EXPECT_EQ(p.ThrustFraction(p.BurnTime() + 1e-9), 0.0);
  EXPECT_EQ(p.ThrustFraction(-1e-9), 0.0);
  // The propellant by the midpoint rule, independent of the trapezoids.
  constexpr int kN = 200000;
  const double h = p.BurnTime() / kN;
  double burned = 0.0;
  for (int k = 0; k < kN; ++k) burned += p.fuel_flow_kgps * p.ThrustFraction((k + 0.5) * h) * h;
  EXPECT_NEAR(burned, p.fuel_mass_kg, 1e-6 * p.fuel_mass_kg);
  // A faster burn (a flow scaled up) shortens the curve and keeps the propellant.
  p.fuel_flow_kgps = 12.5;
  EXPECT_NEAR(p.BurnTime(), 100.0 / 9.0 / 1.25, 1e-12);
}

TEST(ThrustCurve, TheNativeFirstStageGivesItsVacuumImpulseAndBurnsItsCurve) {
  // Stage 1 of the ideal scenario: its rise, flat burn and tail-off flown by the integrator;
  // its vacuum impulse, the sum of (F + p Ae) dt, is Isp_vac g0 x its fuel, whatever the
  // curve (the flow follows the thrust).
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({kKick}));
  const auto& stage = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages[0];
  ASSERT_TRUE(stage.HasThrustCurve());
  ASSERT_TRUE(stage.isp_vacuum_s);
  sim::VehicleSim s(l.scenario, nullptr);
  const double dt = l.scenario.run.step.Seconds();
  double impulse = 0.0, last = 0.0, half_rise_thrust = 0.0;
  bool first = true;
  while (!s.Done() && std::isnan(EventTime(s, "burnout_stage1"))) {
    const auto o = s.Observe();
    const double f_vac = o.thrust_n + o.pressure_pa * stage.nozzle_exit_area_m2;
    if (!first) impulse += 0.5 * (f_vac + last) * dt;  // trapezoids over each step
    if (std::abs(o.time_s - 0.1) < 0.5 * dt) half_rise_thrust = f_vac;
    last = f_vac;
    first = false;
    s.Step();
  }
  const double t_burnout = EventTime(s, "burnout_stage1");
  EXPECT_NEAR(t_burnout, stage.BurnTime(), 1e-9);
  EXPECT_NEAR(stage.BurnTime(), 61.0 * stage.ThrustCurveTimeScale(), 1e-12);
  const double expected = *stage.isp_vacuum_s * core::kG0 * stage.fuel_mass_kg;
  // The last step's part up to the burn-out is left out: at most a step of tail-off thrust.
  EXPECT_NEAR(impulse, expected, 2e-4 * expected);
  // Half-way up the rise: half the vacuum thrust (the rise is 0.2 s, stretched by ~1).
  const double full = *stage.isp_vacuum_s * core::kG0 * stage.fuel_flow_kgps;
  EXPECT_NEAR(half_rise_thrust, 0.5 * full, 1e-3 * full);
}

TEST(Separation, TheNextStageCoastsUnlitAtItsOwnMass) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({kKick}));
  const auto& stages = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages;
  sim::VehicleSim s(l.scenario, nullptr);
  StepTo(s, "stage1_jettison");
  const double t_sep = EventTime(s, "stage1_jettison");
  ASSERT_FALSE(std::isnan(t_sep));
  s.Step();
  ASSERT_TRUE(std::isnan(EventTime(s, "stage2_ignition")));
  const auto o = s.Observe();
  EXPECT_EQ(o.stage, 2.0);
  EXPECT_EQ(o.thrust_n, 0.0);
  EXPECT_NEAR(o.mass_kg, stages[1].gross_mass_kg, 0.05);  // less its RCS propellant, if any
  StepTo(s, "stage2_ignition");
  EXPECT_NEAR(EventTime(s, "stage2_ignition") - t_sep, 0.1, 1e-9);
  EXPECT_NEAR(t_sep - EventTime(s, "burnout_stage1"), 0.1, l.scenario.run.step.Seconds());
}

// The event of that name, or null.
const sim::Event* FindEvent(const sim::VehicleSim& s, const std::string& name) {
  for (const auto& e : s.events()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

TEST(Events, AnEntryFiredByAHappeningIsThatHappeningsEvent) {
  // docs/outputs.md, "Events: one per happening": stage1_burnout fires on the burn-out at the
  // next step boundary and stage1_jettison drops the stage: each is its happening's event.
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({kKick}));
  sim::VehicleSim s(l.scenario, nullptr);
  StepTo(s, "stage2_ignition");
  const sim::Event* burnout = FindEvent(s, "burnout_stage1");
  const sim::Event* separation = FindEvent(s, "stage1_separation");
  ASSERT_NE(burnout, nullptr);
  ASSERT_NE(separation, nullptr);
  EXPECT_EQ(burnout->sequence, "stage1_burnout");
  EXPECT_EQ(separation->sequence, "stage1_jettison");
  EXPECT_EQ(FindEvent(s, "stage1_burnout"), nullptr);
  EXPECT_EQ(FindEvent(s, "stage1_jettison"), nullptr);
  ASSERT_NE(FindEvent(s, "stage2_ignition"), nullptr);  // lights the active stage: no drop
  EXPECT_EQ(FindEvent(s, "stage2_ignition")->sequence, "");
  EXPECT_EQ(separation->state.stage, 2.0);  // after the drop
  // The jettison's timer counts from the entry's step boundary, as before: 0.1 s after it.
  EXPECT_NEAR(separation->time_s - burnout->time_s, 0.1, l.scenario.run.step.Seconds());
}

TEST(Events, AnEntryHeldPastTheHappeningIsItsOwnEvent) {
  // stage1_burnout on a timer 2 s after the burn-out: a happening of its own, the burn-out
  // named by the run alone.
  const scenario::LoadedScenario l = scenario::LoadScenario(
      kIdeal, testing_support::FastUnderSanitizers({kKick, "sequence[0].when={time_s: 63}"}));
  sim::VehicleSim s(l.scenario, nullptr);
  StepTo(s, "stage1_jettison");
  const sim::Event* burnout = FindEvent(s, "burnout_stage1");
  const sim::Event* entry = FindEvent(s, "stage1_burnout");
  ASSERT_NE(burnout, nullptr);
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(burnout->sequence, "");
  EXPECT_NEAR(entry->time_s, 63.0, 1e-9);
  ASSERT_NE(FindEvent(s, "stage1_separation"), nullptr);
  EXPECT_EQ(FindEvent(s, "stage1_separation")->sequence, "stage1_jettison");
}

TEST(Separation, OnlyTheActiveStageSeparatesAndOnlyItsSuccessorIsLit) {
  const auto message = [](const std::vector<std::string>& sets) {
    try {
      scenario::LoadScenario(kIdeal, sets);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  // sequence[1] is stage1_jettison, sequence[2] stage2_ignition.
  EXPECT_NE(message({kKick, "sequence[1].set={separate_stage: 2}"})
                .find("stage 2 cannot be separated: the active stage is 1"),
            std::string::npos);
  EXPECT_NE(
      message({kKick, "sequence[2].set={ignite_stage: 3}"})
          .find("stage 3 cannot be ignited: stage 1 was separated, stage 2 is the active one"),
      std::string::npos);
  EXPECT_NE(message({kKick, "sequence[1].set={separate_stage: 1, ignite_stage: 2}"})
                .find("give either separate_stage or ignite_stage"),
            std::string::npos);
}

TEST(PadClearance, TheKickWaitsUntilTheTowerIsCleared) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({kKick}));
  const auto& g = l.scenario.control.gravity_turn;
  ASSERT_TRUE(g.pad_clearance_m);
  const auto& p = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params;
  sim::VehicleSim s(l.scenario, nullptr);
  double max_tilt_deg = 0.0;
  while (!s.Done() && std::isnan(EventTime(s, "pad_clear"))) {
    max_tilt_deg = std::max(max_tilt_deg, std::abs(90.0 - s.Observe().theta_deg));
    s.Step();
  }
  const double t_clear = EventTime(s, "pad_clear");
  ASSERT_FALSE(std::isnan(t_clear));
  // Vertical until then (the attitude held at lift-off's; no kick).
  EXPECT_LT(max_tilt_deg, 0.01);
  EXPECT_GE(s.Observe().alt_m - l.scenario.initial.alt_m, *g.pad_clearance_m);
  // The closed form of a vertical rise from 1 m/s at the lift-off mass: while the thrust rises
  // (f = t / tr) the acceleration is (f F_vac - p Ae) / m - g, then (F_vac - p Ae) / m - g.
  // Left out: the 1.6 % of mass burned by then and the drag (under 0.5 kPa), together well
  // under 1 % of the time.
  const auto& st = p.stages[0];
  const double m = st.gross_mass_kg, p_pad = p.sea_level_pressure_pa;
  const double f_vac = *st.isp_vacuum_s * core::kG0 * st.fuel_flow_kgps;
  const double tr = 0.2 * st.ThrustCurveTimeScale(), v0 = 1.0, h = *g.pad_clearance_m;
  const double b = p_pad * st.nozzle_exit_area_m2 / m + core::kG0;
  const double v1 = v0 + f_vac / m * tr / 2.0 - b * tr;
  const double h1 = v0 * tr + f_vac / m * tr * tr / 6.0 - b * tr * tr / 2.0;
  const double a2 = f_vac / m - b;
  const double t_expected = tr + (-v1 + std::sqrt(v1 * v1 + 2.0 * a2 * (h - h1))) / a2;
  EXPECT_NEAR(t_clear, t_expected, 0.01 * t_expected);
  // The kick then starts: the pitch leaves the vertical (9 deg/s for 0.5 s, less the lag).
  while (!s.Done() && s.time().Seconds() < t_clear + 0.5) s.Step();
  EXPECT_GT(90.0 - s.Observe().theta_deg, 2.0);
}

TEST(GuidanceEpochs, AnIgnitionRestartsTheStageModel) {
  // Run 182 of the shipped dispersed campaign (master seed 1234, fast setting; its nominal
  // ascent design's kick given): its draws light stage 3 off the nominal epoch, and guidance
  // with the epochs as written burns out 4.1 km off the radius (one of 6 of 400 runs so);
  // restarted at the ignition it reaches the goal.
  const char* mc = ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_mc.yaml";
  const auto fly = [&](bool anchored) {
    const scenario::LoadedScenario l = scenario::LoadScenario(
        mc,
        {"simulation.step_s=0.005", "simulation.integrator=heun", "control.period_s=0.005",
         "control.gravity_turn.kick_pitch_deg=63.60679774997897",
         std::string("guidance.epochs_from_ignitions=") + (anchored ? "true" : "false")},
        {.run_seed = 8932460648661519266ULL});
    sim::VehicleSim s(l.scenario, nullptr);
    s.RunToEnd();
    return std::pair{s.status(), s.insertion()};
  };
  const auto [status_written, in_written] = fly(false);
  // No cut-off (the stage burns out short of the target), or one far off it.
  EXPECT_TRUE(!in_written || std::abs(in_written->radius_error_m) > 1000.0);
  const auto [status_anchored, in_anchored] = fly(true);
  EXPECT_EQ(status_anchored, sim::RunStatus::kCompleted);
  ASSERT_TRUE(in_anchored);
  EXPECT_LT(std::abs(in_anchored->radius_error_m), 10.0);
  EXPECT_LT(std::abs(in_anchored->speed_error_mps), 1.0);
}

}  // namespace
}  // namespace rocket6
