// The shortcuts taken for speed (issue 8) against the long way round, to the last bit: one
// search on an axis that several tables share (aerodynamics and the autopilot's derivatives), the
// discrete tasks' evaluation reused as the first Runge-Kutta stage (under a new gust too), air-data
// angles added on demand, the nozzle on its axis without trigonometry, and the table files parsed
// once per text.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "dynamics/plant.hpp"
#include "gnc/autopilot.hpp"
#include "scenario/scenario_loader.hpp"
#include "scenario/table_files.hpp"
#include "scratch_dir.hpp"
#include "sim/vehicle_sim.hpp"
#include "vehicle/air_data.hpp"
#include "vehicle/slv.hpp"

namespace rocket6 {
namespace {

const char* kFull = ROCKET6_SOURCE_DIR "/scenarios/slv_insertion.yaml";

// Bitwise equality of doubles (NaN equal to NaN of the same bits), with the difference shown.
#define EXPECT_SAME(a, b)                                   \
  EXPECT_TRUE(std::memcmp(&(a), &(b), sizeof(double)) == 0) \
      << #a " = " << (a) << ", " #b " = " << (b) << " (difference " << (a) - (b) << ")"

TEST(Shortcuts, SharedAxisLookupIsTheSearchPerTable) {
  // Tables, not a flight: no ascent design.
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kFull, {}, {.run_seed = {}, .design_ascent = false});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& stage : std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params.stages) {
    ASSERT_TRUE(stage.aero.shared_axes) << "the SLV deck's tables share their axes";
    vehicle::AeroTables separate = stage.aero;
    separate.shared_axes = false;
    for (int i = 0; i < 2000; ++i) {
      // Mach 0 to 30 and alpha 0 to 25 deg: inside, on and beyond the breakpoints.
      const double mach = 15.0 + 15.0 * u(rng);
      const Eigen::Vector3d v_B(std::cos(0.22 * (1 + u(rng))), 0.3 * u(rng), 0.3 * u(rng));
      vehicle::AirData air = vehicle::ComputeAirData(300.0 * mach * v_B.normalized(), 0.1, 300.0);
      if (i % 50 == 0) air.mach = std::round(mach);  // exactly on a breakpoint, often
      const Eigen::Vector3d w(0.01 * u(rng), 0.02 * u(rng), 0.02 * u(rng));
      const auto a = vehicle::SlvAero(stage.aero, air, w, 7.0, stage.xcg_ref_m, 2.032, i % 2);
      const auto b = vehicle::SlvAero(separate, air, w, 7.0, stage.xcg_ref_m, 2.032, i % 2);
      EXPECT_SAME(a.cx, b.cx);
      EXPECT_SAME(a.cy, b.cy);
      EXPECT_SAME(a.cz, b.cz);
      EXPECT_SAME(a.cm, b.cm);
      EXPECT_SAME(a.cn_yaw, b.cn_yaw);
    }
  }
}

TEST(Shortcuts, AirframeDerivativesWithSharedAxesAreThoseOfASearchPerTable) {
  // Tables, not a flight: no ascent design.
  const scenario::LoadedScenario l =
      scenario::LoadScenario(kFull, {}, {.run_seed = {}, .design_ascent = false});
  const auto& slv = std::get<dynamics::SlvModel>(l.scenario.plant.vehicle).params;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& stage : slv.stages) {
    vehicle::StageParams separate = stage;
    separate.aero.shared_axes = false;
    const vehicle::MassProperties mass =
        vehicle::StageMassProperties(stage, 0.3 * stage.fuel_mass_kg);
    for (int i = 0; i < 500; ++i) {
      const double mach = 30.0 * u(rng);
      vehicle::AirData air = vehicle::ComputeAirData(
          300.0 * mach * Eigen::Vector3d(1.0, 0.1 * u(rng), 0.1 * u(rng)).normalized(), 0.2, 300.0);
      if (i % 50 == 0) air.mach = std::round(mach);
      const double alpha_deg = i % 7 == 0 ? 0.0 : 25.0 * u(rng);  // beyond the limit too
      const auto a = vehicle::ComputeAirframeDerivatives(slv, stage, mass, air, 4e5, alpha_deg);
      const auto b = vehicle::ComputeAirframeDerivatives(slv, separate, mass, air, 4e5, alpha_deg);
      for (const auto field :
           {&vehicle::AirframeDerivatives::cla_per_deg, &vehicle::AirframeDerivatives::cma_per_deg,
            &vehicle::AirframeDerivatives::dla, &vehicle::AirframeDerivatives::dma,
            &vehicle::AirframeDerivatives::dmq, &vehicle::AirframeDerivatives::load_limit_mps2}) {
        EXPECT_SAME(a.*field, b.*field);
      }
    }
  }
}

TEST(Shortcuts, AnglesOnDemandAreThoseOfTheFullAirData) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d v(300 * u(rng), 30 * u(rng), 30 * u(rng));
    if (i % 100 == 0) v.y() = v.z() = 0.0;  // no cross flow
    if (i == 500) v.setZero();              // no airspeed
    const vehicle::AirData full = vehicle::ComputeAirData(v, 1.2, 340.0, true);
    vehicle::AirData later = vehicle::ComputeAirData(v, 1.2, 340.0, false);
    vehicle::AddAirDataAngles(later);
    EXPECT_SAME(full.alpha_rad, later.alpha_rad);
    EXPECT_SAME(full.beta_rad, later.beta_rad);
    EXPECT_SAME(full.phi_aero_rad, later.phi_aero_rad);
    EXPECT_SAME(full.alpha_total_rad, later.alpha_total_rad);
  }
}

TEST(Shortcuts, NozzleOnItsAxisWithoutTrigonometry) {
  for (const double eta : {0.0, -0.0, 0.01}) {
    for (const double zeta : {0.0, -0.0, -0.02}) {
      const vehicle::Loads l = vehicle::NozzleLoads(5e5, eta, zeta, 16.84, 7.0);
      // The formula with every sine and cosine taken.
      const Eigen::Vector3d f =
          5e5 * Eigen::Vector3d(std::cos(eta) * std::cos(zeta), std::cos(eta) * std::sin(zeta),
                                -std::sin(eta));
      const Eigen::Vector3d m(0.0, (16.84 - 7.0) * f.z(), -(16.84 - 7.0) * f.y());
      for (int k = 0; k < 3; ++k) {
        EXPECT_SAME(l.f_B_N[k], f[k]);
        EXPECT_SAME(l.m_B_Nm[k], m[k]);
      }
    }
  }
}

// Stage 1 burning, its nozzle commanded off the axis, a gust: the inputs of a step in the
// pitch program.
dynamics::PlantInputs Stage1Inputs() {
  dynamics::PlantInputs u;
  u.vehicle.stage = 0;
  u.vehicle.burning = true;
  u.vehicle.pitch_cmd_rad = 0.01;
  u.vehicle.yaw_cmd_rad = -0.004;
  u.v_gust_B_mps = Eigen::Vector3d(0.1, -0.3, 0.2);
  return u;
}

TEST(Shortcuts, ReusedFirstStageIsTheStepEvaluatedAfresh) {
  // A state of the full-error ascent in the pitch program (nozzle deflected, wind, gust).
  const scenario::LoadedScenario l = scenario::LoadScenario(kFull, {"simulation.end_time_s=20"});
  sim::VehicleSim sim(l.scenario, nullptr);
  sim.RunToEnd();
  const dynamics::PlantParams& p = l.scenario.plant;
  dynamics::PlantInputs u = Stage1Inputs();
  const double t = sim.time().Seconds();
  // Evaluated under an old RCS moment, then given the new one, as the tasks and the step do.
  dynamics::PlantInputs old = u;
  old.m_rcs_B_Nm = Eigen::Vector3d(100.0, 0.0, -2e5);
  u.m_rcs_B_Nm = Eigen::Vector3d(-100.0, 2e5, 0.0);
  dynamics::PlantEval e = dynamics::Evaluate(t, sim.state(), p, old);
  dynamics::SetRcsMoment(e, u.m_rcs_B_Nm);
  for (const auto method : {dynamics::Integrator::kRk4, dynamics::Integrator::kHeun}) {
    dynamics::ContinuousState a = sim.state(), b = sim.state();
    dynamics::IntegrationStep(method, t, 0.005, p, u, a, &e);
    dynamics::IntegrationStep(method, t, 0.005, p, u, b);
    for (int i = 0; i < a.x.size(); ++i) EXPECT_SAME(a.x[i], b.x[i]) << "state element " << i;
    EXPECT_GT((a.x - sim.state().x).norm(), 0.0);
  }
}

TEST(Shortcuts, AnEvaluationUnderANewGustIsTheEvaluationAfresh) {
  // A state of the full-error ascent in weather (the deck's air and wind, a lagged wind) with
  // the nozzle deflected; evaluated under one gust and RCS moment, then under the gust task's
  // next gust, as the tasks and the step's first stage do, against Evaluate under the new one.
  const scenario::LoadedScenario l = scenario::LoadScenario(kFull, {"simulation.end_time_s=30"});
  sim::VehicleSim sim(l.scenario, nullptr);
  sim.RunToEnd();
  const dynamics::PlantParams& p = l.scenario.plant;
  ASSERT_EQ(p.atmosphere, dynamics::AtmosphereModel::kTable);
  ASSERT_GT(p.wind.smoothing_time_s, 0.0);
  dynamics::PlantInputs old = Stage1Inputs();
  old.m_rcs_B_Nm = Eigen::Vector3d(100.0, 0.0, -2e5);
  dynamics::PlantInputs u = old;
  u.v_gust_B_mps = Eigen::Vector3d(-2.0, 1.5, 0.7);
  u.m_rcs_B_Nm = Eigen::Vector3d(-100.0, 2e5, 0.0);
  const double t = sim.time().Seconds();
  for (const auto purpose : {dynamics::EvalPurpose::kDerivatives, dynamics::EvalPurpose::kFull}) {
    dynamics::PlantEval e = dynamics::Evaluate(t, sim.state(), p, old, purpose);
    vehicle::AddAirDataAngles(e.air_data);  // what the gust task does to the tasks' evaluation
    dynamics::EvaluateUnderNewGust(e, sim.state(), p, u, purpose);
    const dynamics::PlantEval fresh = dynamics::Evaluate(t, sim.state(), p, u, purpose);
    const auto& a = e.air_data;
    const auto& b = fresh.air_data;
    for (const auto field :
         {&vehicle::AirData::airspeed_mps, &vehicle::AirData::mach, &vehicle::AirData::qbar_pa,
          &vehicle::AirData::alpha_rad, &vehicle::AirData::beta_rad,
          &vehicle::AirData::alpha_total_rad, &vehicle::AirData::phi_aero_rad}) {
      EXPECT_SAME(a.*field, b.*field);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_SAME(e.loads.f_B_N[k], fresh.loads.f_B_N[k]);
      EXPECT_SAME(e.loads.m_B_Nm[k], fresh.loads.m_B_Nm[k]);
      EXPECT_SAME(e.f_sp_B[k], fresh.f_sp_B[k]);
      EXPECT_SAME(e.g_I[k], fresh.g_I[k]);
      EXPECT_SAME(e.v_WE_D[k], fresh.v_WE_D[k]);
    }
    EXPECT_SAME(e.mass.mass_kg, fresh.mass.mass_kg);
    // The gust did reach the loads: the first evaluation's were different.
    const dynamics::PlantEval before = dynamics::Evaluate(t, sim.state(), p, old, purpose);
    EXPECT_NE(before.loads.f_B_N, fresh.loads.f_B_N);
    // And the derivatives the step integrates from it are the fresh ones, element by element.
    const dynamics::StateVector da = dynamics::DerivativesFrom(e, sim.state(), p, u);
    const dynamics::StateVector db = dynamics::DerivativesFrom(fresh, sim.state(), p, u);
    for (int i = 0; i < da.size(); ++i) EXPECT_SAME(da[i], db[i]) << "derivative " << i;
  }
}

TEST(Shortcuts, TableFileParsedOncePerTextAndEditsAreSeen) {
  const testing_support::ScratchDir dir;
  const std::string file = (dir / "tables.yaml").string();
  const auto write = [&](double v) {
    std::ofstream(file) << "format: rocket6-tables-v1\nheader: {source_file: test}\ntables:\n"
                           "  - name: t\n    value_unit: m\n"
                           "    axes: [{name: alt_m, unit: m, breakpoints: [0, 1]}]\n"
                           "    values: [0, "
                        << v << "]\n";
  };
  write(2.0);
  EXPECT_EQ(scenario::LoadTableFile(file).Require1D("t", {"alt_m", "m"}, "m").Eval(0.5), 1.0);
  EXPECT_EQ(scenario::LoadTableFile(file).Require1D("t", {"alt_m", "m"}, "m").Eval(0.5), 1.0);
  write(4.0);
  EXPECT_EQ(scenario::LoadTableFile(file).Require1D("t", {"alt_m", "m"}, "m").Eval(0.5), 2.0);
  // A bad text after a good one is refused, not answered from the cache.
  std::ofstream(file) << "format: rocket6-tables-v1\n";
  EXPECT_THROW(scenario::LoadTableFile(file), core::InputError);
}

}  // namespace
}  // namespace rocket6
