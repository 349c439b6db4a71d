// The mission step (sim/mission.hpp) alone, without YAML: a scenario built in code, as the loader
// would read it, and a request. References: the heading rules of docs/scenarios.md (initial and
// guidance.target), the closed forms of the payload and thrust-scale shifts (characteristic time
// m0 / flow, burn time fuel / flow), and a due-east launch into the site's own latitude (launch
// azimuth 90 deg on a sphere, to 1e-9 deg). Values set are exact: they are compared with ==.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "sim/mission.hpp"

namespace rocket6 {
namespace {

using core::kDegToRad;
using core::kRadToDeg;

// A two-stage SLV (masses of the paper's upper stages, round numbers) with one guided stage.
sim::Scenario TwoStageSlv() {
  sim::Scenario s;
  s.plant.earth.shape = frames::EarthShape::kSphere;
  s.plant.earth.flattening = 0.0;
  s.initial.lat_rad = 28.5 * kDegToRad;
  s.initial.lon_rad = -80.0 * kDegToRad;
  s.initial.euler_BD.psi_rad = 0.0;
  vehicle::SlvParams slv;
  for (const double gross_kg : {10000.0, 3000.0}) {
    vehicle::StageParams st;
    st.gross_mass_kg = gross_kg;
    st.fuel_mass_kg = 0.7 * gross_kg;
    st.fuel_flow_kgps = gross_kg / 100.0;
    st.isp_s = 280.0;
    st.aero.cn0 = core::Table2D({0.0, 2.0}, {-10.0, 0.0, 10.0}, std::vector<double>(6, 0.0));
    slv.stages.push_back(st);
  }
  slv.alpha_limit_rad = 12.5 * kDegToRad;
  slv.load_limit_g = 6.0;
  s.plant.vehicle = dynamics::SlvModel{slv};
  s.guidance.configured = true;
  s.guidance.ltg.target = {s.plant.earth.semi_major_axis_m + 200e3, 7780.0, 0.0};
  gnc::LtgStageParams guided;
  guided.exhaust_velocity_mps = 2750.0;
  guided.characteristic_time_s = 140.0;
  guided.burnout_epoch_s = 70.0;
  s.guidance.ltg.stages.push_back(guided);
  return s;
}

sim::EventSpec AttitudeEvent(double psi_deg) {
  sim::EventSpec e;
  e.name = "pitch";
  e.action.attitude_cmd = frames::Euler321{psi_deg * kDegToRad, 80.0 * kDegToRad, 0.0};
  return e;
}

const sim::MissionChange* Change(const sim::Mission& m, const std::string& key) {
  for (const auto& c : m.changes) {
    if (c.key == key) return &c;
  }
  return nullptr;
}

TEST(MissionStep, AzimuthMovesTheHeadingAndTheCommandsThatRepeatIt) {
  sim::Scenario s = TwoStageSlv();
  s.initial.euler_BD.psi_rad = 90.0 * kDegToRad;
  s.sequence = {AttitudeEvent(90.0), AttitudeEvent(45.0)};
  sim::MissionRequest req;
  req.heading.psi_rad = s.initial.euler_BD.psi_rad;
  req.heading.azimuth_rad = 100.0 * kDegToRad;
  req.heading.azimuth_from_set = true;  // --set supersedes the file's psi_deg
  req.flight.attitude_cmd = frames::Euler321{90.0 * kDegToRad, 90.0 * kDegToRad, 0.0};
  const sim::Mission m = sim::ResolveMission(req, s);
  const double shift = 100.0 * kDegToRad - 90.0 * kDegToRad;
  EXPECT_EQ(m.scenario.initial.euler_BD.psi_rad, 100.0 * kDegToRad);
  EXPECT_EQ(m.scenario.initial_mode.attitude_cmd.psi_rad, 90.0 * kDegToRad + shift);
  EXPECT_EQ(m.scenario.sequence[0].action.attitude_cmd->psi_rad, 90.0 * kDegToRad + shift);
  EXPECT_EQ(m.scenario.sequence[1].action.attitude_cmd->psi_rad, 45.0 * kDegToRad);
  ASSERT_NE(Change(m, "initial.psi_deg"), nullptr);
  EXPECT_EQ(Change(m, "initial.psi_deg")->value, 100.0 * kDegToRad / kDegToRad);
  EXPECT_NE(Change(m, "flight.attitude_cmd_deg[0]"), nullptr);
  EXPECT_NE(Change(m, "sequence[0].set.attitude_cmd_deg[0]"), nullptr);
  EXPECT_EQ(Change(m, "sequence[1].set.attitude_cmd_deg[0]"), nullptr);
}

TEST(MissionStep, HeadingsGivenInTheSamePlaceMustAgree) {
  sim::Scenario s = TwoStageSlv();
  sim::MissionRequest req;
  req.heading.psi_rad = 0.0;
  req.heading.azimuth_rad = 100.0 * kDegToRad;
  req.heading.azimuth_at = {"s.yaml", 7, 3, "initial.launch_azimuth_deg"};
  try {
    sim::ResolveMission(req, s);
    FAIL() << "a contradiction flew";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where().key, "initial.launch_azimuth_deg");
    EXPECT_EQ(e.where().line, 7);
  }
  // A psi_deg by --set supersedes the file's azimuth: nothing moves.
  req.heading.psi_from_set = true;
  const sim::Mission m = sim::ResolveMission(req, s);
  EXPECT_EQ(m.scenario.initial.euler_BD.psi_rad, 0.0);
  EXPECT_TRUE(m.changes.empty() || Change(m, "initial.psi_deg") == nullptr);
}

TEST(MissionStep, HeadingsThatDifferByATurnAgree) {
  // psi_deg -83 and an azimuth of 277 deg, given in the same place, are one heading.
  sim::Scenario s = TwoStageSlv();
  s.initial.euler_BD.psi_rad = -83.0 * kDegToRad;
  sim::MissionRequest req;
  req.heading.psi_rad = s.initial.euler_BD.psi_rad;
  req.heading.azimuth_rad = 277.0 * kDegToRad;
  const sim::Mission m = sim::ResolveMission(req, s);
  EXPECT_NEAR(
      std::remainder(m.scenario.initial.euler_BD.psi_rad + 83.0 * kDegToRad, 2.0 * core::kPi), 0.0,
      1e-12);
  // One degree apart is still a contradiction.
  req.heading.azimuth_rad = 276.0 * kDegToRad;
  EXPECT_THROW(sim::ResolveMission(req, s), core::InputError);
}

TEST(MissionStep, PlaneOfTheSitesLatitudeIsDueEast) {
  sim::Scenario s = TwoStageSlv();
  sim::MissionRequest req;
  sim::MissionRequest::Plane plane;
  plane.inclination_rad = s.initial.lat_rad;
  req.plane = plane;
  const sim::Mission m = sim::ResolveMission(req, s);
  EXPECT_NEAR(m.scenario.initial.euler_BD.psi_rad * kRadToDeg, 90.0, 1e-9);
  ASSERT_TRUE(m.scenario.guidance.ltg.plane.has_value());
  EXPECT_EQ(m.scenario.guidance.ltg.plane->inclination_rad, s.initial.lat_rad);
  // Below the site's latitude no plane passes over it.
  req.plane->inclination_rad = 20.0 * kDegToRad;
  req.plane->inclination_at.key = "guidance.target.inclination_deg";
  try {
    sim::ResolveMission(req, s);
    FAIL() << "an unreachable plane flew";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where().key, "guidance.target.inclination_deg");
  }
}

TEST(MissionStep, PayloadAndThrustScaleReachStagesAndGuidance) {
  const sim::Scenario s = TwoStageSlv();
  sim::MissionRequest req;
  req.payload_mass_kg = 100.0;
  req.thrust_scales = {1.0, 1.25};
  const sim::Mission m = sim::ResolveMission(req, s);
  const auto& st = std::get<dynamics::SlvModel>(m.scenario.plant.vehicle).params.stages;
  EXPECT_EQ(st[0].gross_mass_kg, 10100.0);
  EXPECT_EQ(st[1].gross_mass_kg, 3100.0);
  EXPECT_EQ(st[0].fuel_flow_kgps, 100.0);
  EXPECT_EQ(st[1].fuel_flow_kgps, 30.0 * 1.25);
  const auto& g = m.scenario.guidance.ltg.stages[0];
  // tau / k + payload / flow; the burn fuel / flow shortens by the factor (1 - k).
  EXPECT_EQ(g.characteristic_time_s, 140.0 / 1.25 + 100.0 / 37.5);
  EXPECT_EQ(g.burnout_epoch_s, 70.0 + 2100.0 / 37.5 * (1.0 - 1.25));
}

TEST(MissionStep, EnvelopeDefaultsAreTheVehiclesAndStatedAsChanges) {
  const sim::Mission m = sim::ResolveMission({}, TwoStageSlv());
  EXPECT_NEAR(*m.scenario.envelope.alpha_total_max_rad * kRadToDeg, 12.5, 1e-12);
  EXPECT_EQ(m.scenario.envelope.load_factor_max_g, 6.0);
  ASSERT_NE(Change(m, "envelope.alpha_limit_deg"), nullptr);
  EXPECT_NEAR(Change(m, "envelope.alpha_limit_deg")->value, 12.5, 1e-12);
  EXPECT_EQ(m.scenario.envelope.aero_range_by_stage.size(), 2u);
  // Given limits stay as given.
  sim::MissionRequest req;
  req.envelope.load_factor_max_g = 3.0;
  const sim::Mission given = sim::ResolveMission(req, TwoStageSlv());
  EXPECT_EQ(given.scenario.envelope.load_factor_max_g, 3.0);
  EXPECT_EQ(Change(given, "envelope.load_limit_g"), nullptr);
  // A rigid body is checked only against the limits given.
  sim::Scenario brick;
  const sim::Mission none = sim::ResolveMission({}, brick);
  EXPECT_FALSE(none.scenario.envelope.load_factor_max_g.has_value());
  EXPECT_TRUE(none.changes.empty());
}

TEST(MissionStep, ProfileSetsEachSwitchAndLeavesReadValues) {
  sim::Scenario s = TwoStageSlv();
  s.guidance.ltg.freeze_tgo_s = 2.0;
  sim::MissionRequest req;
  req.compatibility = sim::OriginalProfile();
  const sim::Mission m = sim::ResolveMission(req, s);
  EXPECT_TRUE(m.scenario.guidance.ltg.ltg_cutoff_ten_steps);
  EXPECT_EQ(m.scenario.guidance.ltg.freeze_tgo_s, 2.0);
  EXPECT_TRUE(m.scenario.initial_mode.rcs_trigger.rcs_original_trigger);
  EXPECT_TRUE(std::get<dynamics::SlvModel>(m.scenario.plant.vehicle)
                  .params.original.aero_roll_angle_dangling_else);
}

TEST(MissionStep, ApsidesTargetAndOneBelowTheSurface) {
  sim::Scenario s = TwoStageSlv();
  sim::MissionRequest req;
  req.apsides = sim::MissionRequest::Apsides{200e3, 200e3, 200e3};
  const sim::Mission m = sim::ResolveMission(req, s);
  const double a = s.plant.earth.semi_major_axis_m;
  EXPECT_NEAR(m.scenario.guidance.ltg.target.radius_m, a + 200e3, 1e-6);
  EXPECT_NEAR(m.scenario.guidance.ltg.target.speed_mps,
              std::sqrt(s.plant.earth.gm_m3ps2 / (a + 200e3)), 1e-6);
  EXPECT_EQ(m.scenario.guidance.ltg.gm_m3ps2, s.plant.earth.gm_m3ps2);
  s.guidance.ltg.target.radius_m = 0.5 * a;
  req = {};
  req.target_at.key = "guidance.target.radius_m";
  EXPECT_THROW(sim::ResolveMission(req, s), core::InputError);
}

TEST(MissionStep, FeasibilityWarnsBeforeFlight) {
  sim::Scenario s = TwoStageSlv();
  s.guidance.ltg.target.speed_mps = 15000.0;  // far beyond two small stages
  const sim::Mission m = sim::ResolveMission({}, s);
  EXPECT_TRUE(m.feasibility.applicable);
  EXPECT_LT(m.feasibility.margin_mps, 0.0);
  ASSERT_EQ(m.scenario.preflight_warnings.size(), 1u);
}

}  // namespace
}  // namespace rocket6
