// The compatibility profile's switches (sim/compatibility.hpp): each reproduces one behaviour of
// the original ROCKET6G, checked here against hand-worked values or an independent computation;
// the whole profile is checked against the original's own time history in tests/cadac/.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/constants.hpp"
#include "dynamics/slv_model.hpp"
#include "env/atmosphere_us76.hpp"
#include "env/gravity.hpp"
#include "gnc/ltg.hpp"
#include "gnc/rcs.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/compatibility.hpp"
#include "vehicle/air_data.hpp"
#include "vehicle/slv.hpp"

namespace rocket6 {
namespace {

using core::kDegToRad;
const char* kBallistic = ROCKET6_SOURCE_DIR "/scenarios/slv_ballistic.yaml";

// The original's rcs_schmitt by hand, dead zone 0.4, hysteresis 0.1: the threshold is
// (0.4 side + 0.1 trend)/2, tested on the previous sample.
TEST(Compatibility, OriginalSchmittTriggerDecidesOnThePreviousSampleAndTrend) {
  gnc::SchmittTriggerParams p;
  p.dead_zone_rad = 0.4;
  p.hysteresis_rad = 0.1;
  // Rising: threshold 0.25.
  EXPECT_EQ(gnc::OriginalSchmittTrigger(0.35, 0.30, p), 1);
  EXPECT_EQ(gnc::OriginalSchmittTrigger(0.30, 0.20, p), 0);  // the previous sample decides
  // Falling inside the band: threshold 0.15, so on even from off (the original's chatter).
  EXPECT_EQ(gnc::OriginalSchmittTrigger(0.15, 0.20, p), 1);
  EXPECT_EQ(gnc::OriginalSchmittTrigger(0.05, 0.10, p), 0);
  // Mirror image.
  EXPECT_EQ(gnc::OriginalSchmittTrigger(-0.35, -0.30, p), -1);
  EXPECT_EQ(gnc::OriginalSchmittTrigger(-0.15, -0.20, p), -1);
  EXPECT_EQ(gnc::OriginalSchmittTrigger(-0.30, -0.20, p), 0);
  // Zero counts as the positive side with a rising trend: no output.
  EXPECT_EQ(gnc::OriginalSchmittTrigger(0.0, 0.0, p), 0);
}

// The lagging airspeed: total alpha acos(u / (V - lag)) reads 0 while u > V - lag.
TEST(Compatibility, LaggingAirspeedHidesSmallTotalAlpha) {
  const double v = 235.0, lag = 0.0219;  // the SLV at 11.3 s, one 1 ms step of 21.9 m/s^2
  // Threshold: cos(alpha) = (V - lag) / V, alpha = 0.78 deg.
  const double threshold = std::acos((v - lag) / v);
  EXPECT_NEAR(threshold / kDegToRad, 0.78, 0.01);
  for (const double alpha_deg : {0.3, 0.7, 0.81, 2.0}) {
    const double a = alpha_deg * kDegToRad;
    const vehicle::AirData d = vehicle::ComputeAirData(
        Eigen::Vector3d(v * std::cos(a), 0.0, v * std::sin(a)), 1.0, 300.0, true, lag);
    const double expected = a < threshold ? 0.0 : std::acos(std::cos(a) * v / (v - lag));
    EXPECT_NEAR(d.alpha_total_rad, expected, 1e-9) << alpha_deg;
    EXPECT_NEAR(d.alpha_rad, a, 1e-12);  // alpha itself is the current one
    EXPECT_NEAR(d.qbar_pa, 0.5 * (v - lag) * (v - lag), 1e-9);
    EXPECT_NEAR(d.mach, (v - lag) / 300.0, 1e-12);
  }
}

// atmosphere76's top: no air from 84.852 km at 186.946 K, speed of sound sqrt(1.4 R T).
TEST(Compatibility, Us76OriginalTopHasNoAirAboveItsLastLayer) {
  const env::AirState below = env::Us76OriginalTop(84000.0), ours = env::Us76(84000.0);
  EXPECT_EQ(below.density_kgpm3, ours.density_kgpm3);
  const env::AirState above = env::Us76OriginalTop(90000.0);
  EXPECT_EQ(above.density_kgpm3, 0.0);
  EXPECT_EQ(above.pressure_pa, 0.0);
  EXPECT_EQ(above.temperature_k, 186.946);
  EXPECT_NEAR(above.speed_of_sound_mps, std::sqrt(1.4 * 287.053 * 186.946), 1e-12);
  EXPECT_GT(env::Us76(90000.0).density_kgpm3, 0.0);  // rocket6's own US76 has air there
}

// The original's cad_grav84 written out (MODELS.md 10.1) in its geocentric north-east-down axes,
// with C20 = -J2 / sqrt(5): g1 = -(GM/r^2) 3 sqrt5 C20 (a/r)^2 sin latc cos latc (north),
// g2 = 0, g3 = (GM/r^2) (1 + 1.5 sqrt5 C20 (a/r)^2 (3 sin^2 latc - 1)) (down). Its north
// component points to the pole, the J2 field's (rocket6's) to the equator: equal and opposite.
TEST(Compatibility, GravityNorthSignIsTheOriginalsCadGrav84) {
  const frames::EarthParams earth;
  const double c20 = -earth.j2 / std::sqrt(5.0);
  for (const double latc_deg : {-60.0, -20.0, 10.0, 34.5, 45.0, 80.0}) {
    const double latc = latc_deg * kDegToRad, lon = 0.7, r = 6.5e6;
    const Eigen::Vector3d u_r(std::cos(latc) * std::cos(lon), std::cos(latc) * std::sin(lon),
                              std::sin(latc));
    const Eigen::Vector3d u_north(-std::sin(latc) * std::cos(lon), -std::sin(latc) * std::sin(lon),
                                  std::cos(latc));
    const double mu_r2 = earth.gm_m3ps2 / (r * r);
    const double a_r2 = std::pow(earth.semi_major_axis_m / r, 2);
    const double g1 = -mu_r2 * 3.0 * std::sqrt(5.0) * c20 * a_r2 * std::sin(latc) * std::cos(latc);
    const double g3 =
        mu_r2 * (1.0 + 1.5 * std::sqrt(5.0) * c20 * a_r2 * (3.0 * std::pow(std::sin(latc), 2) - 1));
    const Eigen::Vector3d original = g1 * u_north - g3 * u_r;
    const Eigen::Vector3d got = env::GravitationOriginalNorthSign(r * u_r, earth);
    EXPECT_LT((got - original).norm(), 1e-12 * mu_r2) << latc_deg;
    const Eigen::Vector3d ours = env::Gravitation(r * u_r, earth);
    EXPECT_NEAR(ours.dot(u_north), -g1, 1e-12 * mu_r2) << latc_deg;
    EXPECT_NEAR(ours.dot(u_r), -g3, 1e-12 * mu_r2) << latc_deg;
  }
}

// The original's series integrals against the exact ones (which match quadrature,
// Ltg.ThrustIntegralsMatchQuadrature): L exact; S, Q, P, H within their series' error; J low by
// the dropped a1x (2/3) term: 14 % at tb / tau = 0.5 (docs/deviations.md 20).
TEST(Compatibility, SeriesThrustIntegralsDropTwoThirdsInJ) {
  gnc::LtgParams p;
  p.stages = {{3000.0, 100.0, 50.0}};          // tau 100 s, tb 50 s: x = 0.5
  const double vgo = -3000.0 * std::log(0.5);  // what the stage gives: tb = 50 s
  const gnc::ThrustIntegrals exact = gnc::ComputeThrustIntegrals(p, 0.0, 0.0, vgo);
  p.ltg_series_integrals = true;
  const gnc::ThrustIntegrals series = gnc::ComputeThrustIntegrals(p, 0.0, 0.0, vgo);
  EXPECT_EQ(series.tgo, exact.tgo);
  EXPECT_NEAR(series.l, exact.l, 1e-9 * exact.l);
  EXPECT_NEAR(series.s, exact.s, 0.02 * exact.s);
  EXPECT_NEAR(series.q, exact.q, 0.02 * exact.q);
  EXPECT_NEAR(series.p, exact.p, 0.03 * exact.p);
  // By hand: a = vex / tau = 30 m/s^2, a tb^2 / 2 = 37500; a1 = 4/3, a2 = 2, a1x = 1/3,
  // a2xsq = 2/3: J = 37500 (1 + a2xsq / 2) = 50000 with the integer division (57917 with it
  // 2/3); exactly vex tau (-ln(1 - x) - x) = 57944.2.
  EXPECT_NEAR(series.j, 50000.0, 1e-6);
  EXPECT_NEAR(exact.j, 3000.0 * 100.0 * (std::log(2.0) - 0.5), 1e-6);
  EXPECT_NEAR(series.j / exact.j, 0.863, 0.001);
}

// The original's slopes near the alpha limit (20 deg): cla kept from the previous cycle once
// alpha + 3 reaches it, cma once alpha does; below, both at the current alpha.
TEST(Compatibility, SlopesAreKeptNearTheAlphaLimit) {
  const scenario::LoadedScenario l = scenario::LoadScenario(kBallistic, {});
  vehicle::SlvParams slv = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params;
  slv.original.autopilot_derivatives_at_alpha = true;
  const auto& stage = slv.stages[0];
  const auto mass = vehicle::StageMassProperties(stage, 0.0);
  vehicle::AirData air;
  air.mach = 2.0;
  air.airspeed_mps = 600.0;
  air.qbar_pa = 50000.0;
  vehicle::AirframeDerivatives held;
  held.cla_per_deg = 1.0;
  held.cma_per_deg = -1.0;
  const auto at = [&](double alpha_deg) {
    return vehicle::ComputeAirframeDerivatives(slv, stage, mass, air, 1.4e6, alpha_deg, &held);
  };
  const auto window = [&](double lo, double hi) {
    return (stage.aero.cn0.Eval(air.mach, hi) - stage.aero.cn0.Eval(air.mach, lo)) / (hi - lo);
  };
  const auto free = at(10.0);
  EXPECT_NEAR(free.cla_per_deg, window(7.0, 13.0), 1e-12);
  const auto near = at(18.0);  // 18 + 3 >= 20: cla kept, cma fresh with the kept cla
  EXPECT_EQ(near.cla_per_deg, 1.0);
  const double dclm =
      (stage.aero.clm0.Eval(air.mach, 21.0) - stage.aero.clm0.Eval(air.mach, 15.0)) / 6.0;
  EXPECT_NEAR(near.cma_per_deg, dclm - 1.0 * (stage.xcg_ref_m - mass.xcg_m) / slv.ref_length_m,
              1e-12);
  const auto beyond = at(21.0);  // both kept
  EXPECT_EQ(beyond.cla_per_deg, 1.0);
  EXPECT_EQ(beyond.cma_per_deg, -1.0);
  // rocket6's own way clamps the window 3 deg below the limit instead.
  slv.original.autopilot_derivatives_at_alpha = false;
  const auto own = vehicle::ComputeAirframeDerivatives(slv, stage, mass, air, 1.4e6, 21.0, &held);
  EXPECT_NEAR(own.cla_per_deg, window(14.0, 20.0), 1e-12);
}

// Each switch's flag, read from the module parameters it sets, by the switch's own key: the key
// is the flag's name, nothing renamed on the way.
std::map<std::string, bool> Flags(const sim::Scenario& s) {
  const auto& slv = std::get<dynamics::SlvModel>(s.plant.vehicle).params.original;
  return {
      {"autopilot_derivatives_at_alpha", slv.autopilot_derivatives_at_alpha},
      {"aero_roll_angle_dangling_else", slv.aero_roll_angle_dangling_else},
      {"pitch_damping_rate_in_deg", slv.pitch_damping_rate_in_deg},
      {"yaw_gain_dnb", s.control.autopilot.yaw_gain_dnb},
      {"rcs_original_trigger", s.control.rcs_trigger.rcs_original_trigger},
      {"rcs_euler_angle_errors", s.control.rcs_euler_angle_errors},
      {"air_data_lag_one_step", s.plant.air_data_lag_one_step},
      {"us76_vacuum_above_84852_m", s.plant.us76_vacuum_above_84852_m},
      {"gravity_j2_north_reversed", s.plant.gravity_j2_north_reversed},
      {"ltg_series_integrals", s.guidance.ltg.ltg_series_integrals},
      {"ltg_cutoff_ten_steps", s.guidance.ltg.ltg_cutoff_ten_steps},
      {"ltg_oblique_range_to_go", s.guidance.ltg.ltg_oblique_range_to_go},
      {"ltg_coast_as_burn", s.guidance.ltg.ltg_coast_as_burn},
  };
}

// compatibility.profile rocket6g turns every switch on, a switch set alone overrides it, and
// the switches reach the modules' parameters, each to the flag of its own name.
TEST(Compatibility, ProfileTurnsEverySwitchOnAndASwitchOverridesIt) {
  const scenario::LoadedScenario own = scenario::LoadScenario(kBallistic, {});
  const scenario::LoadedScenario all =
      scenario::LoadScenario(kBallistic, {"compatibility.profile=rocket6g"});
  const auto own_flags = Flags(own.scenario);
  const auto all_flags = Flags(all.scenario);
  ASSERT_EQ(all_flags.size(), sim::kCompatibilitySwitches.size());
  for (const sim::CompatibilitySwitch& sw : sim::kCompatibilitySwitches) {
    const std::string key(sw.key);
    ASSERT_EQ(all_flags.count(key), 1u) << key;
    EXPECT_FALSE(own_flags.at(key)) << key;
    EXPECT_TRUE(all_flags.at(key)) << key;
    EXPECT_TRUE(all.effective["compatibility"][key].as<bool>()) << key;
  }
  EXPECT_TRUE(all.scenario.initial_mode.rcs_trigger.rcs_original_trigger);
  const scenario::LoadedScenario but_one = scenario::LoadScenario(
      kBallistic, {"compatibility.profile=rocket6g", "compatibility.rcs_original_trigger=false"});
  EXPECT_FALSE(but_one.scenario.control.rcs_trigger.rcs_original_trigger);
  EXPECT_FALSE(but_one.scenario.initial_mode.rcs_trigger.rcs_original_trigger);
  EXPECT_TRUE(but_one.scenario.guidance.ltg.ltg_oblique_range_to_go);
}

// A switch writes nothing over a value read: with the profile, guidance.freeze_tgo_s stays as
// given, in the parameters and in the effective scenario, and the original's cut-off
// (ltg_cutoff_ten_steps) is what does without the freeze.
TEST(Compatibility, ProfileLeavesFreezeTgoAsRead) {
  const scenario::LoadedScenario s = scenario::LoadScenario(
      ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml", {"compatibility.profile=rocket6g"},
      {.run_seed = {}, .design_ascent = false});         // the keys resolved, not a flight
  EXPECT_EQ(s.scenario.guidance.ltg.freeze_tgo_s, 1.0);  // the default (gnc/ltg.hpp)
  EXPECT_EQ(s.effective["guidance"]["freeze_tgo_s"].as<double>(), 1.0);
  EXPECT_TRUE(s.scenario.guidance.ltg.ltg_cutoff_ten_steps);
}

}  // namespace
}  // namespace rocket6
