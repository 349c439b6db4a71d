#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/plant.hpp"
#include "frames/rotations.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::dynamics {
namespace {

// A vacuum plant: no atmosphere, no aerodynamics, point-mass gravity, non-rotating Earth.
PlantParams VacuumPlant() {
  PlantParams p;
  p.atmosphere = AtmosphereModel::kNone;
  p.earth.gravity = frames::GravityModel::kPointMass;
  p.earth.omega_radps = 0.0;
  return p;
}

ContinuousState CircularOrbit(const PlantParams& p, double radius_m) {
  ContinuousState s;
  s.r_BI_I() = Eigen::Vector3d(radius_m, 0, 0);
  s.v_BI_I() = Eigen::Vector3d(0, std::sqrt(p.earth.gm_m3ps2 / radius_m), 0);
  s.set_q_IB(Eigen::Quaterniond::Identity());
  return s;
}

double OrbitPositionError(double h_s, double duration_s, Integrator method = Integrator::kRk4) {
  const PlantParams p = VacuumPlant();
  const double r0 = 6.9e6;
  ContinuousState s = CircularOrbit(p, r0);
  const int n = static_cast<int>(std::lround(duration_s / h_s));
  StepHistory history;  // the two-step method's; the one-step methods do not read it
  for (int i = 0; i < n; ++i) {
    IntegrationStep(method, i * h_s, h_s, p, PlantInputs{}, s, nullptr, &history);
  }
  // Analytic circular motion: angle n t with mean motion sqrt(GM / r^3).
  const double w = std::sqrt(p.earth.gm_m3ps2 / (r0 * r0 * r0));
  const double ang = w * n * h_s;
  const Eigen::Vector3d exact(r0 * std::cos(ang), r0 * std::sin(ang), 0);
  return (s.r_BI_I() - exact).norm();
}

TEST(Rk4, GlobalErrorFallsSixteenfoldPerHalvedStep) {
  // 1000 s of a circular orbit against the analytic solution; steps large enough that the
  // truncation error dominates round-off.
  const double e1 = OrbitPositionError(40.0, 1000.0);
  const double e2 = OrbitPositionError(20.0, 1000.0);
  const double e3 = OrbitPositionError(10.0, 1000.0);
  EXPECT_NEAR(e1 / e2, 16.0, 1.6);  // fourth order: 2^4 within 10 %
  EXPECT_NEAR(e2 / e3, 16.0, 1.6);
}

TEST(Heun, GlobalErrorFallsFourfoldPerHalvedStep) {
  // The same orbit, Heun's method at shorter steps (second order: its error is larger).
  const double e1 = OrbitPositionError(4.0, 1000.0, Integrator::kHeun);
  const double e2 = OrbitPositionError(2.0, 1000.0, Integrator::kHeun);
  const double e3 = OrbitPositionError(1.0, 1000.0, Integrator::kHeun);
  EXPECT_NEAR(e1 / e2, 4.0, 0.4);  // second order: 2^2 within 10 %
  EXPECT_NEAR(e2 / e3, 4.0, 0.4);
  // And not the fourth order method by mistake: at the same step RK4 is far closer.
  EXPECT_GT(e3, 100.0 * OrbitPositionError(1.0, 1000.0, Integrator::kRk4));
}

TEST(Ab2, GlobalErrorFallsFourfoldPerHalvedStep) {
  // The same orbit, the two-step Adams-Bashforth method (second order, one evaluation a step;
  // Heun's step starts it).
  const double e1 = OrbitPositionError(4.0, 1000.0, Integrator::kAb2);
  const double e2 = OrbitPositionError(2.0, 1000.0, Integrator::kAb2);
  const double e3 = OrbitPositionError(1.0, 1000.0, Integrator::kAb2);
  EXPECT_NEAR(e1 / e2, 4.0, 0.4);
  EXPECT_NEAR(e2 / e3, 4.0, 0.4);
  // Not the one-step method by mistake: measured 3.83 m against Heun's 3.61 m at 1 s, far
  // apart against the micrometres of rounding.
  const double heun = OrbitPositionError(1.0, 1000.0, Integrator::kHeun);
  EXPECT_GT(std::abs(e3 - heun), 0.05);
  // Without a history to keep it is Heun's step, bit for bit.
  const PlantParams p = VacuumPlant();
  ContinuousState a = CircularOrbit(p, 6.9e6), b = a;
  for (int i = 0; i < 10; ++i) {
    IntegrationStep(Integrator::kAb2, i * 1.0, 1.0, p, PlantInputs{}, a);
    IntegrationStep(Integrator::kHeun, i * 1.0, 1.0, p, PlantInputs{}, b);
  }
  EXPECT_EQ(a.x, b.x);
}

TEST(Ab2, HeldInputsAreHeldOverTheStep) {
  // A body at rest, a constant moment switched on after two steps: its rate is then exactly
  // M / J (t - t_on), as a method that holds the input over each step gives. The two-step
  // method told of the switch (the slope under the last step's inputs) gives it; not told, it
  // extrapolates the jump and flies the switch half a step early (M / J h / 2 more).
  PlantParams p = VacuumPlant();
  p.earth.gm_m3ps2 = 1e-30;  // no gravity to speak of
  RigidBodyModel body;
  body.mass.J_B_kgm2 = Eigen::Vector3d(2.0, 4.0, 4.0).asDiagonal();
  body.mass.J_B_inv = body.mass.J_B_kgm2.inverse();
  p.vehicle = body;
  const double h = 0.01, m_nm = 3.0, j = 4.0;
  const auto fly = [&](bool told) {
    ContinuousState s = CircularOrbit(VacuumPlant(), 6.9e6);
    s.v_BI_I().setZero();
    StepHistory history;
    PlantInputs u;
    for (int i = 0; i < 10; ++i) {
      PlantInputs now = u;
      if (i == 2) now.m_rcs_B_Nm = Eigen::Vector3d(0, m_nm, 0);
      if (told && i == 2) history.f_under_last_inputs = Derivatives(i * h, s, p, u);
      Ab2Step(i * h, h, p, now, s, history);
      u = now;
    }
    return s.w_BI_B().y();
  };
  const double exact = m_nm / j * (8 * h);
  EXPECT_NEAR(fly(true), exact, 1e-12 * exact);
  EXPECT_NEAR(fly(false), exact + m_nm / j * 0.5 * h, 1e-9 * exact);
}

// The stiffest state of the SLV, its nozzle (second order, 100 rad/s, damping 0.7), at the
// 5 ms step of --step 0.005 (w h = 0.5), against the analytic step response from rest
// (test_actuator.cpp gives it): through the plant's own steps, a 1 deg pitch command.
double NozzleStepResponseError(Integrator method, double h_s) {
  // The plant alone: no ascent design (its flights are not this test's).
  const scenario::LoadedScenario l =
      scenario::LoadScenario(ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml", {},
                             {.run_seed = {}, .design_ascent = false});
  const sim::VehicleSim sim(l.scenario, nullptr);
  ContinuousState s = sim.state();
  PlantInputs u;
  const double xc = 1.0 * M_PI / 180.0, wn = 100.0, z = 0.7, wd = wn * std::sqrt(1 - z * z);
  u.vehicle.pitch_cmd_rad = xc;  // through the deck's TVC gain 1
  double worst = 0.0;
  const int n = static_cast<int>(std::lround(0.2 / h_s));
  StepHistory history;
  for (int k = 1; k <= n; ++k) {
    IntegrationStep(method, (k - 1) * h_s, h_s, l.scenario.plant, u, s, nullptr, &history);
    const double t = k * h_s, e = std::exp(-z * wn * t);
    const double x =
        xc * (1 - e * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
    worst = std::max(worst, std::abs(SlvModel::EtaRad(s) - x));
  }
  return worst / xc;
}

TEST(Heun, NozzleResponseAtTheFastStep) {
  const double heun = NozzleStepResponseError(Integrator::kHeun, 0.005);
  const double rk4 = NozzleStepResponseError(Integrator::kRk4, 0.005);
  const double heun_1ms = NozzleStepResponseError(Integrator::kHeun, 0.001);
  // Measured: Heun 3.4 % of the command at 5 ms, 0.10 % at 1 ms (second order: about 25x
  // for 5x the step; 34x here), RK4 0.04 % at 5 ms. What --integrator heun gives up, for half
  // the evaluations.
  EXPECT_LT(heun, 0.04);
  EXPECT_GT(heun, 0.02);
  EXPECT_GT(heun / heun_1ms, 15.0);
  EXPECT_LT(heun / heun_1ms, 45.0);
  EXPECT_LT(rk4, 1e-3);
}

TEST(Ab2, NozzleResponseAtTheDecksStep) {
  const double at_1ms = NozzleStepResponseError(Integrator::kAb2, 0.001);
  const double at_5ms = NozzleStepResponseError(Integrator::kAb2, 0.005);
  // Measured: 0.23 % of the command at the decks' 1 ms (Heun 0.10 %), 6.3 % at 5 ms (Heun
  // 3.4 %): second order (27x for 5x the step), stable at both, and why the native scenarios'
  // fast setting stays Heun's (docs/performance.md).
  EXPECT_LT(at_1ms, 0.004);
  EXPECT_LT(at_5ms, 0.08);
  EXPECT_GT(at_5ms / at_1ms, 15.0);
  EXPECT_LT(at_5ms / at_1ms, 45.0);
}

TEST(Dynamics, PointMassOrbitConservesEnergyAndAngularMomentumOverOnePeriod) {
  const PlantParams p = VacuumPlant();
  ContinuousState s;
  // An eccentric orbit (perigee 6600 km, apogee ~ 9000 km) inclined 30 deg.
  s.r_BI_I() = Eigen::Vector3d(6.6e6, 0, 0);
  const double v = 8600.0;
  s.v_BI_I() = Eigen::Vector3d(0, v * std::cos(0.5236), v * std::sin(0.5236));
  s.set_q_IB(Eigen::Quaterniond::Identity());
  const auto energy = [&](const ContinuousState& st) {
    return 0.5 * st.v_BI_I().squaredNorm() - p.earth.gm_m3ps2 / st.r_BI_I().norm();
  };
  const double e0 = energy(s);
  const Eigen::Vector3d h0 = s.r_BI_I().cross(s.v_BI_I());
  const double a = -p.earth.gm_m3ps2 / (2 * e0);
  const double period = 2 * M_PI * std::sqrt(a * a * a / p.earth.gm_m3ps2);
  const double h = 0.1;
  const int n = static_cast<int>(period / h);
  for (int i = 0; i < n; ++i) Rk4Step(i * h, h, p, PlantInputs{}, s);
  EXPECT_LT(std::abs(energy(s) - e0) / std::abs(e0), 1e-9);
  EXPECT_LT((s.r_BI_I().cross(s.v_BI_I()) - h0).norm() / h0.norm(), 1e-9);
}

TEST(Dynamics, TorqueFreeAsymmetricBodyConservesAngularMomentumAndEnergy) {
  PlantParams p = VacuumPlant();
  p.earth.gm_m3ps2 = 1e-30;  // gravity plays no part in the rotation; keep it negligible
  // Full tensor with products of inertia (NESC brick principal moments, rotated).
  Eigen::Matrix3d j;
  j << 0.00256821, -0.0002, 0.0001,  //
      -0.0002, 0.00842101, -0.0003,  //
      0.0001, -0.0003, 0.00975465;
  RigidBodyModel& body = std::get<RigidBodyModel>(p.vehicle);
  body.mass.J_B_kgm2 = j;
  body.mass.J_B_inv = j.inverse();
  ContinuousState s;
  s.r_BI_I() = Eigen::Vector3d(7e6, 0, 0);
  s.set_q_IB(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())));
  // Near the intermediate axis: the motion tumbles, a demanding case for the integrator.
  s.w_BI_B() = Eigen::Vector3d(0.1745, 0.3491, 0.5236);
  const auto momentum_I = [&](const ContinuousState& st) -> Eigen::Vector3d {
    return st.q_IB().toRotationMatrix() * (j * st.w_BI_B());
  };
  const auto energy = [&](const ContinuousState& st) {
    return 0.5 * st.w_BI_B().dot(j * st.w_BI_B());
  };
  const Eigen::Vector3d h0 = momentum_I(s);
  const double e0 = energy(s);
  const double h = 0.001;
  for (int i = 0; i < 30000; ++i) Rk4Step(i * h, h, p, PlantInputs{}, s);  // 30 s, as NESC case 2
  EXPECT_LT((momentum_I(s) - h0).norm() / h0.norm(), 1e-9);
  EXPECT_LT(std::abs(energy(s) - e0) / e0, 1e-9);
  EXPECT_NEAR(s.q_IB().norm(), 1.0, 1e-15);
}

TEST(Dynamics, BodyAtRestOnRotatingEarthStaysAtRestWrtEarth) {
  PlantParams p;
  p.atmosphere = AtmosphereModel::kNone;
  ContinuousState s;
  // 1 m above the ellipsoid surface at rest wrt Earth is not an equilibrium (gravity pulls
  // it down); here we only check the kinematics: a body co-rotating with the Earth has
  // w_BE_B = 0 and v_BE_D = 0 at t = 0.
  s.r_BI_I() = frames::GeodeticToEcef({0.5, 1.0, 100.0}, p.earth);
  s.v_BI_I() = p.earth.w_EI_I().cross(s.r_BI_I());
  s.set_q_IB(Eigen::Quaterniond::Identity());
  s.w_BI_B() = p.earth.w_EI_I();
  const PlantEval e = Evaluate(0.0, s, p, PlantInputs{});
  EXPECT_LT(e.v_BE_D.norm(), 1e-9);
  EXPECT_LT(e.w_BE_B.norm(), 1e-18);
  EXPECT_NEAR(e.geodetic.alt_m, 100.0, 1e-6);
}

}  // namespace
}  // namespace rocket6::dynamics
