// The shipped ascents fly inside the flight envelope the issues set as the goal: total angle
// of attack <= 20 deg whenever q-bar >= 1 kPa, inside the aero tables' 30 deg while q-bar >=
// 100 Pa, load factor within the deck's alimitx 5 g (issue 14); q-bar x total alpha <= 200
// kPa deg over the whole flight and body rate <= 10 deg/s after lift-off clearance (issue 29:
// what a trajectory review asks; the peaks of every step, EnvelopeMonitor's); at the scenarios'
// 1 ms step and at the fast setting, with the insertion goals kept (ideal: |dr| <= 0.2 m,
// |dv| <= 0.05 m/s, |dgamma| <= 0.003 deg).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::sim {
namespace {

struct Peaks : Recorder {
  double alpha_high_q_deg = 0.0;   ///< while q-bar >= 1 kPa
  double alpha_any_air_deg = 0.0;  ///< while q-bar >= 100 Pa
  double load_g = 0.0;
  void Record(const Observation& o) override {
    const double a = std::abs(o.alpha_total_deg);
    if (o.qbar_pa >= 1000.0) alpha_high_q_deg = std::max(alpha_high_q_deg, a);
    if (o.qbar_pa >= 100.0) alpha_any_air_deg = std::max(alpha_any_air_deg, a);
    load_g = std::max({load_g, std::abs(o.load_factor_g), std::abs(o.lateral_g)});
  }
};

void ExpectInsideTheEnvelope(const std::string& scenario, const std::vector<std::string>& sets,
                             bool ideal) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(std::string(ROCKET6_SOURCE_DIR) + "/scenarios/" + scenario,
                             testing_support::FastUnderSanitizers(sets));
  Peaks peaks;
  VehicleSim s(l.scenario, &peaks);
  s.RunToEnd();
  EXPECT_LE(peaks.alpha_high_q_deg, 20.0) << scenario;
  EXPECT_LE(peaks.alpha_any_air_deg, 30.0) << scenario;
  EXPECT_LE(peaks.load_g, 5.0) << scenario;
  const EnvelopeReport e = s.envelope().Report();
  EXPECT_LE(e.qbar_alpha_kpadeg.value, 200.0) << scenario << " at " << e.qbar_alpha_kpadeg.time_s;
  EXPECT_LE(e.alpha_total_high_qbar_deg.value, 20.0) << scenario;
  // The gravity turn's kick starts at 0.5 s, once the vehicle has left the pad: the whole
  // flight's peak is after it.
  EXPECT_LE(e.body_rate_degps.value, 10.0) << scenario << " at " << e.body_rate_degps.time_s;
  EXPECT_TRUE(e.exceeded.empty()) << scenario;
  ASSERT_TRUE(s.insertion()) << scenario;
  if (ideal) {
    EXPECT_LE(std::abs(s.insertion()->radius_error_m), 0.2);
    EXPECT_LE(std::abs(s.insertion()->speed_error_mps), 0.05);
    EXPECT_LE(std::abs(s.insertion()->flight_path_angle_error_deg), 0.003);
  }
}

const std::vector<std::string> kFast = {"simulation.step_s=0.005", "control.period_s=0.005",
                                        "simulation.integrator=heun"};

TEST(EnvelopeGoal, IdealAscent) {
  ExpectInsideTheEnvelope("slv_insertion_ideal.yaml", {}, true);
  ExpectInsideTheEnvelope("slv_insertion_ideal.yaml", kFast, true);
}

TEST(EnvelopeGoal, AscentThroughTheWeatherWithSensorErrors) {
  ExpectInsideTheEnvelope("slv_insertion.yaml", {}, false);
  ExpectInsideTheEnvelope("slv_insertion.yaml", kFast, false);
}

// Twice the deck's wind (a four-sigma draw of slv_insertion_mc.yaml's): with the -0.38 g pitch
// program alone the vehicle departed after staging (169 deg at 63 s); with the RCS holding it
// through the coast and the cone about the air-relative velocity it stayed below 9 deg; the
// gravity turn (zero lift: the vehicle weathervanes into the wind) and the steering bound keep
// it inside every limit above.
TEST(EnvelopeGoal, TwiceTheDeckWind) {
  ExpectInsideTheEnvelope("slv_insertion.yaml", {"wind.speed_scale=2"}, false);
}

}  // namespace
}  // namespace rocket6::sim
