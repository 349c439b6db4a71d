// The SLV's vehicle models against independent references: the rocket equation, burn times
// from the deck's fuel and flow, static margins computed by hand from the aero deck, and the
// deck's alpha and load limits during the pitch program.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/constants.hpp"
#include "dynamics/slv_model.hpp"
#include "gnc/autopilot.hpp"
#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"
#include "vehicle/slv.hpp"

namespace rocket6 {
namespace {

const char* kBallistic = ROCKET6_SOURCE_DIR "/scenarios/slv_ballistic.yaml";

class Buffer : public sim::Recorder {
 public:
  void Record(const sim::Observation& o) override { rows.push_back(o); }
  std::vector<sim::Observation> rows;
};

// The SLV model's own states and discontinuities, by hand: burn-out (fuel - expended) / flow
// after t with the motor burning, none without; the state at burn-out and at ignition; nothing
// outside the model's segment touched. Exact: the same expressions.
TEST(SlvModel, BurnoutAndIgnitionActOnItsSegment) {
  dynamics::SlvModel m;
  m.params.stages.resize(1);
  m.params.stages[0].fuel_mass_kg = 1000.0;
  m.params.stages[0].fuel_flow_kgps = 8.0;
  dynamics::ContinuousState s;
  s.x.setConstant(0.5);
  s.x[dynamics::SlvModel::kFuel] = 400.0;
  const dynamics::ContinuousState before = s;
  dynamics::VehicleCommands c;
  c.burning = true;
  EXPECT_EQ(*m.BurnoutTime(5.0, s, c), 5.0 + 600.0 / 8.0);
  EXPECT_EQ(m.FuelRemainingKg(s, c), 600.0);
  c.burning = false;
  EXPECT_FALSE(m.BurnoutTime(5.0, s, c).has_value());
  m.Burnout(s, c);
  EXPECT_EQ(m.FuelExpendedKg(s), 1000.0);
  EXPECT_EQ(m.FuelRemainingKg(s, c), 0.0);
  m.StartStage(s);
  EXPECT_EQ(m.FuelExpendedKg(s), 0.0);
  EXPECT_EQ(dynamics::SlvModel::EtaRad(s), 0.0);
  EXPECT_EQ(dynamics::SlvModel::ZetaRad(s), 0.0);
  EXPECT_EQ(s.x.segment<4>(dynamics::SlvModel::kNozzle).squaredNorm(), 0.0);
  for (int i = 0; i < dynamics::kStateSize; ++i) {
    const bool in_model =
        i >= dynamics::ContinuousState::kModel &&
        i < dynamics::ContinuousState::kModel + dynamics::ContinuousState::kModelSize;
    if (!in_model) {
      EXPECT_EQ(s.x[i], before.x[i]) << "state element " << i;
    }
  }
}

// Stage `n` (1-based) burning in vacuum, without gravity, far from Earth, attitude fixed:
// the speed gained must be Isp g0 ln(m0 / m1) (Tsiolkovsky), and burn-out must come at
// fuel / flow seconds.
void RocketEquation(int n) {
  scenario::LoadedScenario l = scenario::LoadScenario(
      kBallistic, testing_support::FastUnderSanitizers(
                      {"atmosphere.model=none", "earth.gravity=point_mass", "earth.gm_m3ps2=1e-9",
                       "earth.rotating=false", "initial.alt_m=1e8", "flight.control=none",
                       "flight.ignite_stage=" + std::to_string(n), "sequence=[]",
                       "simulation.end_time_s=120", "simulation.stop_at_ground=false"}));
  const auto& stage = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages[n - 1];
  sim::VehicleSim sim(l.scenario, nullptr);
  const double v0 = sim.state().v_BI_I().norm();
  sim.RunToEnd();
  const double dv = sim.state().v_BI_I().norm() - v0;
  const double expected =
      stage.isp_s * core::kG0 *
      std::log(stage.gross_mass_kg / (stage.gross_mass_kg - stage.fuel_mass_kg));
  EXPECT_NEAR(dv / expected, 1.0, 1e-6) << "stage " << n << ": dv " << dv << " m/s";
  bool found = false;
  for (const auto& e : sim.events()) {
    if (e.name == "burnout_stage" + std::to_string(n)) {
      found = true;
      EXPECT_NEAR(e.time_s, stage.fuel_mass_kg / stage.fuel_flow_kgps, 1e-9);
    }
  }
  EXPECT_TRUE(found) << "no burn-out event";
}

TEST(Slv, RocketEquationStage1) { RocketEquation(1); }
TEST(Slv, RocketEquationStage2) { RocketEquation(2); }
TEST(Slv, RocketEquationStage3) { RocketEquation(3); }

// The motor as built (vehicle.stages[].thrust_misalignment_*, cg_offset_*, roll_torque_nm):
// stage 3 burning in vacuum, nozzle at rest, against the loads by hand. A misalignment e in
// pitch turns the thrust to T (cos e, 0, -sin e) with the moment arm T sin e about pitch; an
// offset z of the centre of mass gives the axial thrust the arm -z T about pitch; the swirl's
// roll moment acts while the stage burns.
dynamics::PlantEval StageThreeAtIgnition(std::vector<std::string> sets) {
  std::vector<std::string> base = {"atmosphere.model=none",   "earth.gravity=point_mass",
                                   "earth.gm_m3ps2=1e-9",     "earth.rotating=false",
                                   "initial.alt_m=1e8",       "flight.control=none",
                                   "flight.ignite_stage=3",   "sequence=[]",
                                   "simulation.end_time_s=1", "simulation.stop_at_ground=false"};
  base.insert(base.end(), sets.begin(), sets.end());
  // The simulation holds the scenario by reference: it must outlive the simulation.
  const scenario::LoadedScenario l = scenario::LoadScenario(kBallistic, base);
  const sim::VehicleSim sim(l.scenario, nullptr);
  return sim.EvaluatePlant();
}

TEST(Slv, MisalignedThrustOffsetCentreOfMassAndSwirl) {
  const dynamics::PlantEval ideal = StageThreeAtIgnition({});
  const auto& f0 = ideal.loads.f_B_N;
  const double thrust = f0.x();
  ASSERT_GT(thrust, 1e4);
  EXPECT_EQ(f0.y(), 0.0);
  EXPECT_EQ(f0.z(), 0.0);
  EXPECT_EQ(ideal.m_without_rcs_B_Nm.norm(), 0.0);

  const double e = 0.25 * core::kDegToRad;
  const dynamics::PlantEval mis =
      StageThreeAtIgnition({"vehicle.stages[2].thrust_misalignment_pitch_deg=0.25"});
  const scenario::LoadedScenario l = scenario::LoadScenario(kBallistic, {});
  const double nozzle_station_m =
      std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.nozzle_station_m;
  const double arm_m = nozzle_station_m - mis.mass.xcg_m;  // the nozzle behind the centre of mass
  EXPECT_NEAR(mis.loads.f_B_N.x(), thrust * std::cos(e), 1e-9 * thrust);
  EXPECT_NEAR(mis.loads.f_B_N.z(), -thrust * std::sin(e), 1e-9 * thrust);
  EXPECT_NEAR(mis.m_without_rcs_B_Nm.y(), -arm_m * thrust * std::sin(e), 1e-9 * thrust);
  EXPECT_EQ(mis.m_without_rcs_B_Nm.x(), 0.0);
  // The stage's own nozzle station gives the arm.
  const dynamics::PlantEval own =
      StageThreeAtIgnition({"vehicle.stages[2].thrust_misalignment_pitch_deg=0.25",
                            "vehicle.stages[2].nozzle_station_m=5.84"});
  EXPECT_NEAR(own.m_without_rcs_B_Nm.y(), -(5.84 - own.mass.xcg_m) * thrust * std::sin(e),
              1e-9 * thrust);

  const dynamics::PlantEval off = StageThreeAtIgnition({"vehicle.stages[2].cg_offset_z_m=0.002"});
  EXPECT_NEAR(off.m_without_rcs_B_Nm.y(), -0.002 * thrust, 1e-9 * thrust);
  EXPECT_NEAR(off.m_without_rcs_B_Nm.z(), 0.0, 1e-9 * thrust);
  const dynamics::PlantEval off_y = StageThreeAtIgnition({"vehicle.stages[2].cg_offset_y_m=0.002"});
  EXPECT_NEAR(off_y.m_without_rcs_B_Nm.z(), 0.002 * thrust, 1e-9 * thrust);

  const dynamics::PlantEval swirl = StageThreeAtIgnition({"vehicle.stages[2].roll_torque_nm=40"});
  EXPECT_EQ(swirl.m_without_rcs_B_Nm.x(), 40.0);
  EXPECT_EQ(swirl.loads.f_B_N, ideal.loads.f_B_N);
}

TEST(Slv, BurnTimesFromTheDeck) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kBallistic, testing_support::FastUnderSanitizers({}));
  const auto& s = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages;
  // MODELS.md 10.4: 31175/514.1, 9552/189.1, 3291/44.77 s.
  EXPECT_NEAR(s[0].BurnTime(), 60.64, 0.005);
  EXPECT_NEAR(s[1].BurnTime(), 50.51, 0.005);
  EXPECT_NEAR(s[2].BurnTime(), 73.51, 0.005);
}

// Static margin at Mach 0.8, total alpha 5 deg, from the deck's cn0slv3 and clm0slv3 rows
// at Mach 0.8 (alpha 2 and 8 deg): cn0 0.0717, 0.3620; clm0 0.1237, 0.4694 (about
// xcg_ref 8.6435 m, d = 2.032 m). By hand:
//   cla = (0.3620 - 0.0717)/6 = 0.0483833 per deg, dclm0 = (0.4694 - 0.1237)/6 = 0.0576167,
//   cma = dclm0 - cla (xcg_ref - xcg)/d.
// Full (xcg 10.53 m): cma = 0.1025353, margin -cma/cla = -2.11925 calibres (unstable);
// empty (xcg 6.76 m): cma = 0.0127688, margin -0.263913 (still unstable). The SLV has no fins:
// its centre of pressure lies ahead of the centre of mass and the autopilot must stabilise it.
TEST(Slv, StaticMarginFromTheAeroDeckIsNegative) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kBallistic, testing_support::FastUnderSanitizers({}));
  const auto& slv = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params;
  const auto& stage = slv.stages[0];
  vehicle::AirData air;
  air.mach = 0.8;
  air.airspeed_mps = 260.0;
  air.alpha_total_rad = 5.0 * core::kDegToRad;
  air.qbar_pa = 20000.0;
  for (const double fuel : {0.0, stage.fuel_mass_kg}) {
    const auto mass = vehicle::StageMassProperties(stage, fuel);
    const auto d = vehicle::ComputeAirframeDerivatives(slv, stage, mass, air, 1.4e6, 5.0);
    EXPECT_NEAR(d.cla_per_deg, 0.0483833, 1e-6);
    const double cma = 0.0576167 - 0.0483833 * (8.6435 - mass.xcg_m) / 2.032;
    EXPECT_NEAR(d.cma_per_deg, cma, 1e-6);
    EXPECT_NEAR(d.static_margin_cal, fuel == 0.0 ? -2.11925 : -0.263913, 1e-4);
    EXPECT_LT(d.static_margin_cal, 0.0);
  }
}

TEST(Slv, MassPropertiesInterpolateInFuelExpended) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kBallistic, testing_support::FastUnderSanitizers({}));
  const auto& st = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages[0];
  const auto half = vehicle::StageMassProperties(st, 0.5 * st.fuel_mass_kg);
  EXPECT_DOUBLE_EQ(half.mass_kg, 48984.0 - 31175.0 / 2);
  EXPECT_DOUBLE_EQ(half.xcg_m, (10.53 + 6.76) / 2);
  EXPECT_DOUBLE_EQ(half.trans_moi_kgm2, (671.62e3 + 158.83e3) / 2);
  // Burnt out: 17 809 kg (MODELS.md 10.4).
  EXPECT_DOUBLE_EQ(vehicle::StageMassProperties(st, st.fuel_mass_kg).mass_kg, 17809.0);
}

// The pitch program (t = 10 s to stage-1 burn-out) must respect the deck's limits:
// total alpha below alplimx = 20 deg and the load factor below alimitx = 5 g.
TEST(Slv, PitchProgramStaysInsideTheDeckLimits) {
  const scenario::LoadedScenario l = scenario::LoadScenario(
      kBallistic, testing_support::FastUnderSanitizers({"simulation.end_time_s=61"}));
  Buffer rec;
  sim::VehicleSim sim(l.scenario, &rec);
  sim.RunToEnd();
  ASSERT_EQ(sim.status(), sim::RunStatus::kCompleted);
  double max_alpha = 0.0, max_beta = 0.0, max_n = 0.0;
  for (const auto& o : rec.rows) {
    if (o.time_s < 10.0) continue;
    max_alpha = std::max(max_alpha, o.alpha_total_deg);
    max_beta = std::max(max_beta, std::abs(o.beta_deg));
    max_n = std::max(max_n, std::hypot(o.load_factor_g, o.lateral_g));
  }
  EXPECT_LT(max_alpha, 20.0);
  EXPECT_LT(max_beta, 20.0);
  EXPECT_LT(max_n, 5.0);
  // And it does climb: above 20 km at burn-out, pitched over from the vertical.
  EXPECT_GT(rec.rows.back().alt_m, 20000.0);
  EXPECT_LT(rec.rows.back().theta_deg, 80.0);
}

}  // namespace
}  // namespace rocket6
