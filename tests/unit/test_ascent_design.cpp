// Issue 29's ascent: the steering bound's shape (continuous, no step), the slew of the
// commanded direction, stage 1's gravity turn (zero lift after the kick: no angle of attack at
// max q, and the launch plane held against the deck's wind), and its design before flight
// (deterministic, and at the best of its merit: a kick a degree either side leaves less fuel).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "frames/geodetic.hpp"
#include "gnc/attitude_control.hpp"
#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/ascent_design.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6 {
namespace {

using core::kDegToRad;
using core::kRadToDeg;

const std::string kIdeal = std::string(ROCKET6_SOURCE_DIR) + "/scenarios/slv_insertion_ideal.yaml";
const std::string kFull = std::string(ROCKET6_SOURCE_DIR) + "/scenarios/slv_insertion.yaml";
// The design's own setting (10 ms Heun): a run at it flies what the design's flights fly, and
// the design is the same from any scenario step up to it.
const std::vector<std::string> kDesignSetting = {"simulation.step_s=0.01", "control.period_s=0.01",
                                                 "simulation.integrator=heun"};

gnc::SteeringBound Bound() {
  gnc::SteeringBound b;
  b.enabled = true;
  return b;
}

// min(150 kPa deg / q, 18 deg max(1, 1 kPa / q)): the structural bound at high q-bar, the angle
// itself in between, growing as 1/q below 1 kPa to a half turn at 18 deg * 1 kPa / 180 deg.
TEST(SteeringBound, ValuesOfItsThreeParts) {
  const gnc::SteeringBound b = Bound();
  EXPECT_NEAR(gnc::AllowedSteeringAngle(b, 100e3) * kRadToDeg, 1.5, 1e-12);
  EXPECT_NEAR(gnc::AllowedSteeringAngle(b, 5e3) * kRadToDeg, 18.0, 1e-12);
  EXPECT_NEAR(gnc::AllowedSteeringAngle(b, 500.0) * kRadToDeg, 36.0, 1e-12);
  EXPECT_NEAR(gnc::AllowedSteeringAngle(b, 100.0), core::kPi, 1e-12);  // 180 deg: capped
  EXPECT_EQ(gnc::AllowedSteeringAngle(b, 0.0), core::kPi);
  gnc::SteeringBound off = b;
  off.enabled = false;
  EXPECT_EQ(gnc::AllowedSteeringAngle(off, 100e3), core::kPi);
}

// No step anywhere: over q-bar from 10 Pa to 200 kPa in steps of 0.1 %, the angle allowed
// changes by less than 0.2 % of itself from one to the next (the cone's tiers jumped from 27
// to 180 deg at 100 Pa and from 18 to 27 deg at 1 kPa).
TEST(SteeringBound, IsContinuousInQbar) {
  const gnc::SteeringBound b = Bound();
  double previous = gnc::AllowedSteeringAngle(b, 10.0);
  for (double q = 10.0 * 1.001; q < 200e3; q *= 1.001) {
    const double a = gnc::AllowedSteeringAngle(b, q);
    EXPECT_LE(std::abs(a - previous), 2e-3 * std::max(a, previous)) << q;
    EXPECT_LE(a, previous);  // it never grows with q-bar
    previous = a;
  }
}

// The slew: a direction turns toward another by at most the angle given, in their plane.
TEST(SteeringBound, TurnTowardMovesAtMostTheAngleGiven) {
  const Eigen::Vector3d from = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d to = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  const Eigen::Vector3d u = gnc::TurnToward(from, to, 0.1);
  EXPECT_NEAR(u.norm(), 1.0, 1e-15);
  EXPECT_NEAR(std::acos(u.dot(from)), 0.1, 1e-12);
  EXPECT_NEAR(std::acos(std::clamp(u.dot(to), -1.0, 1.0)), core::kPi / 2 - 0.1, 1e-12);
  EXPECT_NEAR(u.dot(from.cross(to).normalized()), 0.0, 1e-15);  // in their plane
  EXPECT_EQ(gnc::TurnToward(from, to, 2.0), to);                // close enough: the target
}

sim::VehicleSim FlyToEnd(const scenario::LoadedScenario& l) {
  sim::VehicleSim s(l.scenario, nullptr);
  s.RunToEnd();
  return s;
}

// The design is a pure function of the scenario: loaded twice, the same kick to the last bit;
// it converged, and the effective scenario names it.
TEST(AscentDesign, IsDeterministicAndRecorded) {
  // Under the sanitizers one design (ADispersedRunFliesTheNominalsDesign's) goes through the
  // design's code; two more here would add 50 s and no other path.
  if (testing_support::Sanitized()) GTEST_SKIP() << "designs twice: the Release suite's";
  const auto a = scenario::LoadScenario(kIdeal, kDesignSetting),
             b = scenario::LoadScenario(kIdeal, kDesignSetting);
  ASSERT_TRUE(a.scenario.ascent_design);
  ASSERT_TRUE(b.scenario.ascent_design);
  EXPECT_EQ(a.scenario.ascent_design->kick_pitch_rad, b.scenario.ascent_design->kick_pitch_rad);
  EXPECT_TRUE(a.scenario.ascent_design->converged) << a.scenario.ascent_design->note;
  EXPECT_EQ(*a.scenario.control.gravity_turn.kick_pitch_rad,
            a.scenario.ascent_design->kick_pitch_rad);
  // Named so that loading the effective scenario flies the same kick, to the last bit.
  EXPECT_EQ(a.effective["control"]["gravity_turn"]["kick_pitch_deg"].as<double>() * kDegToRad,
            a.scenario.ascent_design->kick_pitch_rad);
  // Given, the kick is not designed: the effective scenario reloaded flies without a design.
  const auto given = scenario::LoadScenario(
      kIdeal, {"control.gravity_turn.kick_pitch_deg=60", "simulation.end_time_s=1"});
  EXPECT_FALSE(given.scenario.ascent_design);
}

// The designed kick is the best of its neighbours by the design's own merit, the fuel left at
// an insertion (flown here at the design's setting, outside the design).
TEST(AscentDesign, TheDesignedKickLeavesMoreFuelThanADegreeEitherSide) {
  if (testing_support::Sanitized())
    GTEST_SKIP() << "a design and three flights: the Release suite's";
  const auto l = scenario::LoadScenario(kIdeal, kDesignSetting);
  const double kick_deg = l.scenario.ascent_design->kick_pitch_rad * kRadToDeg;
  const auto fuel_at = [&](double deg) {
    std::vector<std::string> sets = kDesignSetting;
    sets.push_back("control.gravity_turn.kick_pitch_deg=" + std::to_string(deg));
    const auto s = FlyToEnd(scenario::LoadScenario(kIdeal, sets));
    EXPECT_TRUE(s.insertion()) << deg;
    return s.insertion() ? s.insertion()->fuel_remaining_kg : 0.0;
  };
  const double best = FlyToEnd(l).insertion()->fuel_remaining_kg;
  EXPECT_NEAR(best, l.scenario.ascent_design->fuel_left_kg, 1e-9);
  EXPECT_GT(best, fuel_at(kick_deg - 1.0));
  EXPECT_GT(best, fuel_at(kick_deg + 1.0));
}

// The design stops a flight once it is beyond the limits where it can only rank below a clean
// insertion it is compared with (issue 34: the grid's ends in the dense air or lofted beyond
// the tables). Flying every flight to its end gives the same design to the last bit: on the
// ideal ascent, where the grid holds clean insertions; at 250 kg of payload, where no flight
// inserts; and with three times the pitching moment, where every flight goes beyond the
// limits, the stopped flights are flown again and the design ranks them by how far beyond.
TEST(AscentDesign, StoppingFlightsBeyondTheLimitsChangesNoDesign) {
  if (testing_support::Sanitized()) GTEST_SKIP() << "six designs: the Release suite's";
  for (const std::string payload : {"vehicle.payload_mass_kg=0", "vehicle.payload_mass_kg=250",
                                    "vehicle.aero_scale.pitch_moment=3"}) {
    std::vector<std::string> sets = kDesignSetting;
    sets.push_back(payload);
    const auto l = scenario::LoadScenario(kIdeal, sets);
    ASSERT_TRUE(l.scenario.ascent_design) << payload;
    sim::Scenario s = l.scenario;
    s.control.gravity_turn.kick_pitch_rad.reset();  // as the loader had it before its design
    const sim::AscentDesignReport stopped = sim::DesignGravityTurn(s);
    const sim::AscentDesignReport full = sim::DesignGravityTurn(s, {.stop_beyond_limits = false});
    for (const auto* d :
         {&stopped, l.scenario.ascent_design ? &*l.scenario.ascent_design : nullptr}) {
      EXPECT_EQ(d->kick_pitch_rad, full.kick_pitch_rad) << payload;
      EXPECT_EQ(d->fuel_left_kg, full.fuel_left_kg) << payload;
      EXPECT_EQ(d->staging_steer_angle_rad, full.staging_steer_angle_rad) << payload;
      EXPECT_EQ(d->staging_qbar_pa, full.staging_qbar_pa) << payload;
      EXPECT_EQ(d->stage1_qbar_alpha_max_parad, full.stage1_qbar_alpha_max_parad) << payload;
      EXPECT_EQ(d->stage1_alpha_max_rad, full.stage1_alpha_max_rad) << payload;
      EXPECT_EQ(d->zero_lift_time_s, full.zero_lift_time_s) << payload;
      EXPECT_EQ(d->flights, full.flights) << payload;
      EXPECT_EQ(d->converged, full.converged) << payload;
      EXPECT_EQ(d->note, full.note) << payload;
    }
    EXPECT_EQ(full.converged, payload.ends_with("=0")) << payload << ": " << full.note;
    if (payload.ends_with("=3")) {  // ranked by how far beyond: not the grid's first pitch
      EXPECT_NE(full.kick_pitch_rad, sim::kDesignKickPitchMinDeg * kDegToRad);
    }
  }
}

// Brent's search stops where its parabola through three clean insertions puts the vertex within
// a quarter of the tolerance of the best (issue 34): on the ideal ascent and at 200 kg of
// payload it finds the same kick to the last bit in two flights fewer than Brent's bracket
// rule; at 100 kg it stops two flights sooner at a kick that leaves 0.006 kg less, inside the
// 0.01 kg the parabola's merit falls a quarter tolerance from its vertex; with a turn-rate
// limit the solution saturates on, where a miss lies between the insertions near the best and
// no parabola fits, the search is Brent's, flight for flight.
TEST(AscentDesign, StoppingAtTheParabolasVertexSavesFlights) {
  if (testing_support::Sanitized()) GTEST_SKIP() << "eight designs: the Release suite's";
  for (const std::string set :
       {"vehicle.payload_mass_kg=0", "vehicle.payload_mass_kg=200", "vehicle.payload_mass_kg=100",
        "guidance.turn_rate_limit_radps=0.002"}) {
    std::vector<std::string> sets = kDesignSetting;
    sets.push_back(set);
    sets.push_back("control.gravity_turn.kick_pitch_deg=60");  // loaded without a design
    sim::Scenario s = scenario::LoadScenario(kIdeal, sets).scenario;
    s.control.gravity_turn.kick_pitch_rad.reset();
    const sim::AscentDesignReport vertex = sim::DesignGravityTurn(s);
    const sim::AscentDesignReport bracket = sim::DesignGravityTurn(s, {.stop_at_vertex = false});
    EXPECT_TRUE(vertex.converged) << set << ": " << vertex.note;
    if (set.ends_with("=100")) {
      EXPECT_NE(vertex.kick_pitch_rad, bracket.kick_pitch_rad) << set;
      EXPECT_LT(vertex.fuel_left_kg, bracket.fuel_left_kg) << set;
      EXPECT_GT(vertex.fuel_left_kg, bracket.fuel_left_kg - 0.01) << set;
    } else {
      EXPECT_EQ(vertex.kick_pitch_rad, bracket.kick_pitch_rad) << set;
      EXPECT_EQ(vertex.fuel_left_kg, bracket.fuel_left_kg) << set;
    }
    EXPECT_EQ(vertex.flights, bracket.flights - (set.starts_with("guidance") ? 0 : 2)) << set;
  }
}

// The optimised ascent (control.gravity_turn.optimise): its flight, flown as a run, is the design
// flight it reports, it leaves more fuel than the default design (5.0 kg at 60 flights, 5.1 at
// 181: docs/ascent.md), the effective scenario names every value it chose, and a dispersed
// run flies the nominal's.
TEST(AscentDesign, TheOptimisedAscentBeatsTheDefaultAndIsFlownAsReported) {
  if (testing_support::Sanitized()) GTEST_SKIP() << "80 pre-flight flights: the Release suite's";
  std::vector<std::string> sets = kDesignSetting;
  sets.push_back("control.gravity_turn.optimise=true");
  sets.push_back("control.gravity_turn.optimise_max_flights=60");
  const auto l = scenario::LoadScenario(kIdeal, sets);
  ASSERT_TRUE(l.scenario.ascent_design);
  const auto& d = *l.scenario.ascent_design;
  ASSERT_TRUE(d.optimised);
  const auto& o = *d.optimised;
  EXPECT_TRUE(d.converged) << d.note;
  EXPECT_LE(o.flights, 60);
  EXPECT_EQ(d.flights, o.flights + o.default_flights);
  EXPECT_GT(d.fuel_left_kg, o.default_fuel_left_kg + 2.0);
  // The stage 2 -> 3 coast is the only one it may lengthen (stage 1 -> 2 lies in the air).
  ASSERT_EQ(o.coasts.size(), 1u);
  EXPECT_EQ(o.coasts[0].ignite_stage, 3);
  EXPECT_GE(o.coasts[0].coast_s, o.coasts[0].written_s);
  const auto s = FlyToEnd(l);
  ASSERT_TRUE(s.insertion());
  EXPECT_NEAR(s.insertion()->fuel_remaining_kg, d.fuel_left_kg, 1e-9);
  // Inside the design's limits over the whole flight.
  const sim::EnvelopeReport env = s.envelope().Report();
  EXPECT_LE(env.qbar_alpha_kpadeg.value, sim::kDesignQbarAlphaMaxKpaDeg);
  EXPECT_LE(env.body_rate_degps.value, sim::kDesignBodyRateMaxDegps);
  const auto& g = l.effective["control"]["gravity_turn"];
  EXPECT_EQ(g["kick_start_s"].as<double>(), o.kick_start_s);
  EXPECT_NEAR(g["kick_rate_degps"].as<double>() * kDegToRad, o.kick_rate_radps, 1e-15);
  for (std::size_t k = 0; k < o.coasts[0].events.size(); ++k) {
    EXPECT_EQ(
        l.effective["sequence"][o.coasts[0].events[k]]["when"]["after_previous_s"].as<double>(),
        o.coasts[0].delays_s[k]);
  }
}

// The optimiser's refusal: it chooses the kick pitch, so a pitch given contradicts it.
TEST(AscentDesign, OptimiseRefusesAKickPitchGiven) {
  try {
    scenario::LoadScenario(
        kIdeal, {"control.gravity_turn.optimise=true", "control.gravity_turn.kick_pitch_deg=60"});
    FAIL() << "loaded";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimised ascent chooses the kick pitch"),
              std::string::npos)
        << e.what();
  }
}

// A load that asks for no design (the scenario fuzzer's) makes none and gives no kick pitch.
TEST(AscentDesign, NoneWhenTheLoadAsksForNone) {
  const auto l =
      scenario::LoadScenario(kIdeal, kDesignSetting, {.run_seed = {}, .design_ascent = false});
  EXPECT_FALSE(l.scenario.ascent_design);
  EXPECT_FALSE(l.scenario.control.gravity_turn.kick_pitch_rad);
  EXPECT_FALSE(l.effective["control"]["gravity_turn"]["kick_pitch_deg"]);
}

// A dispersed run flies the nominal's design (the pre-flight design of a real vehicle), not one
// of its own draws.
TEST(AscentDesign, ADispersedRunFliesTheNominalsDesign) {
  const auto t = scenario::ScenarioTemplate::FromFile(
      std::string(ROCKET6_SOURCE_DIR) + "/scenarios/slv_insertion_mc.yaml", kDesignSetting);
  const auto run = t.Sample(12345u);
  ASSERT_TRUE(t.nominal().scenario.ascent_design);
  EXPECT_EQ(*run.scenario.control.gravity_turn.kick_pitch_rad,
            t.nominal().scenario.ascent_design->kick_pitch_rad);
}

// Zero lift: after the kick the nozzle flies no normal acceleration, so through max q the angle
// of attack is that of the wind's changes only (ideal: none); the flight's largest q-bar x
// alpha lies outside stage 1's zero-lift phase.
TEST(GravityTurn, NoAngleOfAttackThroughMaxQ) {
  struct AtMaxQ : sim::Recorder {
    double qbar_pa = 0.0, alpha_deg = 0.0;
    void Record(const sim::Observation& o) override {
      if (o.qbar_pa > qbar_pa) qbar_pa = o.qbar_pa, alpha_deg = o.alpha_total_deg;
    }
  } rec;
  const auto l = scenario::LoadScenario(kIdeal, testing_support::FastUnderSanitizers({}));
  sim::VehicleSim s(l.scenario, &rec);
  s.RunToEnd();
  ASSERT_TRUE(s.zero_lift_time_s());
  EXPECT_GT(rec.qbar_pa, 100e3);
  EXPECT_LT(rec.alpha_deg, 0.2);
}

// The distance of a point from the launch plane (through the site along the heading, and the
// Earth's centre).
double FromLaunchPlaneM(const sim::Scenario& s, const sim::Observation& o) {
  const auto& in = s.initial;
  const Eigen::Vector3d site =
      frames::GeodeticToEcef({in.lat_rad, in.lon_rad, in.alt_m}, s.plant.earth);
  const Eigen::Vector3d h_D(std::cos(in.euler_BD.psi_rad), std::sin(in.euler_BD.psi_rad), 0.0);
  const Eigen::Vector3d n =
      site.cross(frames::T_DE(in.lat_rad, in.lon_rad).transpose() * h_D).normalized();
  const Eigen::Vector3d r = frames::GeodeticToEcef(
      {o.lat_deg * kDegToRad, o.lon_deg * kDegToRad, o.alt_m}, s.plant.earth);
  return r.dot(n);
}

// Through the deck's wind the plane hold keeps stage 1 near its launch plane: at burn-out a
// fifth of the distance the crosswind drifts it without the hold (measured 163 m against 846 m).
TEST(GravityTurn, TheLaunchPlaneIsHeldAgainstTheWind) {
  const auto off_plane_at_burnout = [&](bool hold) {
    std::vector<std::string> sets = kDesignSetting;
    sets.push_back(std::string("control.gravity_turn.hold_launch_plane=") +
                   (hold ? "true" : "false"));
    sets.push_back("control.gravity_turn.kick_pitch_deg=52.2");
    const auto l = scenario::LoadScenario(kFull, sets);
    const auto s = FlyToEnd(l);
    for (const auto& e : s.events()) {
      if (e.name == "burnout_stage1") return std::abs(FromLaunchPlaneM(l.scenario, e.state));
    }
    ADD_FAILURE() << "no stage-1 burn-out";
    return 0.0;
  };
  const double held = off_plane_at_burnout(true), drifted = off_plane_at_burnout(false);
  EXPECT_LT(held, 300.0);
  EXPECT_LT(held, drifted / 3.0);
}

}  // namespace
}  // namespace rocket6
