#pragma once

#include <Eigen/Core>
#include <optional>

#include "dynamics/state.hpp"
#include "dynamics/vehicle_model.hpp"
#include "env/atmosphere_us76.hpp"
#include "env/weather_atmosphere.hpp"
#include "env/wind.hpp"
#include "frames/earth.hpp"
#include "frames/geodetic.hpp"
#include "vehicle/air_data.hpp"
#include "vehicle/airframe_derivatives.hpp"
#include "vehicle/constant_aero.hpp"
#include "vehicle/slv.hpp"

namespace rocket6::dynamics {

enum class AtmosphereModel { kNone, kUs76, kTable };

/// Everything the continuous dynamics depend on; constant during a run.
struct PlantParams {
  frames::EarthParams earth;
  AtmosphereModel atmosphere = AtmosphereModel::kUs76;
  /// US76 as the original's atmosphere76: no air from 84.852 km (docs/deviations.md 3).
  bool us76_vacuum_above_84852_m = false;
  /// Gravity's J2 north component with the original's sign (docs/deviations.md 37).
  bool gravity_j2_north_reversed = false;
  /// The original's air data one step old: the airspeed in alpha', Mach and dynamic pressure
  /// lags by its change over the last step (docs/deviations.md 36; the simulation feeds the lag).
  bool air_data_lag_one_step = false;
  /// US76's seven layers continued isothermally above 86 km (atmosphere.above_86km).
  bool us76_isothermal_top = false;
  env::WeatherAtmosphereParams table_atmosphere;
  env::WindParams wind;
  VehicleModel vehicle;  ///< the vehicle model flown, with its parameters
};

/// Inputs held constant over one integration step: the outputs of the discrete tasks and the
/// flight mode. The derivative reads them and never changes them.
struct PlantInputs {
  VehicleCommands vehicle;  ///< stage, motor, control commands; the model reads what it has
  Eigen::Vector3d m_rcs_B_Nm = Eigen::Vector3d::Zero();    ///< RCS moment, body axes
  Eigen::Vector3d v_gust_B_mps = Eigen::Vector3d::Zero();  ///< turbulence, body axes
  /// The original's air data lag one integration step behind the motion: the airspeed that
  /// normalises the total angle of attack, Mach and dynamic pressure is this much below the
  /// current one (docs/deviations.md 36). 0: the current airspeed (rocket6's own physics).
  double airspeed_lag_mps = 0.0;
};

/// Quantities derived from the state at one instant: the derivative needs some of them and the
/// recorder shows them. One function computes them so that both agree by construction.
struct PlantEval {
  double t_s = 0.0;      ///< the instant evaluated
  Eigen::Matrix3d T_DI;  ///< local level (NED) wrt inertial: T_DE T_EI
  Eigen::Matrix3d T_BI;
  frames::Geodetic geodetic;   ///< longitude Earth-fixed
  Eigen::Vector3d v_BE_D;      ///< velocity wrt Earth, NED, m/s
  Eigen::Vector3d w_BE_B;      ///< body rate wrt Earth, rad/s
  Eigen::Vector3d v_WE_D;      ///< mean wind the vehicle sees (smoothed if so chosen), NED, m/s
  Eigen::Vector3d v_WE_D_raw;  ///< wind at the vehicle's altitude before smoothing
  /// Velocity wrt the mean air (the wind, without the gust), body axes, m/s: what
  /// EvaluateUnderNewGust starts from.
  Eigen::Vector3d v_BA_B_mean;
  env::AirState air;
  vehicle::AirData air_data;
  vehicle::MassProperties mass;        ///< current mass properties
  ModelEval model;                     ///< what the vehicle model adds (its M::Eval)
  vehicle::Loads aero_loads;           ///< aerodynamic force and moment, body axes
  vehicle::Loads loads;                ///< all external non-gravitational loads, body axes
  Eigen::Vector3d m_without_rcs_B_Nm;  ///< loads.m_B_Nm before the RCS moment is added
  Eigen::Vector3d f_sp_B;              ///< specific force (non-gravitational acceleration), body
  Eigen::Vector3d g_I;                 ///< gravitational acceleration, inertial axes, m/s^2
};

/// Ambient air at a geodetic altitude for the chosen model.
env::AirState Atmosphere(const PlantParams& p, double alt_m);

/// What an evaluation is for: kFull fills every field; kDerivatives, inside the integrator,
/// leaves the angles nothing downstream of the derivatives reads (geodetic latitude and
/// longitude, and alpha, beta and phi' for a model whose derivatives do not read them) NaN.
enum class EvalPurpose { kFull, kDerivatives };

PlantEval Evaluate(double t_s, const ContinuousState& s, const PlantParams& p, const PlantInputs& u,
                   EvalPurpose purpose = EvalPurpose::kFull);

/// Makes e what Evaluate gives under inputs with this RCS moment (the only input that
/// changes between the discrete tasks' evaluation and the integration step's first stage).
void SetRcsMoment(PlantEval& e, const Eigen::Vector3d& m_rcs_B_Nm);

/// Makes e, which Evaluate made at state s for `purpose` under inputs that differ from u in
/// the gust and the RCS moment alone, what Evaluate gives under u: the air data and the loads
/// again; the geodetic frame, the air, the wind and gravity, which the gust does not touch, as
/// they are (the gust task draws a new gust after the tasks' evaluation: docs/performance.md).
void EvaluateUnderNewGust(PlantEval& e, const ContinuousState& s, const PlantParams& p,
                          const PlantInputs& u, EvalPurpose purpose);

/// Time derivative of the continuous state: Newton's law in the inertial frame, Euler's
/// equations in body axes (the vehicle model's inertia; no dI/dt or jet-damping term, as the
/// original), quaternion kinematics q' = 1/2 q (x) (0, w_BI_B), the vehicle model's states (SLV:
/// fuel flow, nozzle actuator dynamics).
/// Pure: no I/O, no randomness, no allocation.
StateVector Derivatives(double t_s, const ContinuousState& s, const PlantParams& p,
                        const PlantInputs& u);
/// The same from an evaluation e = Evaluate(t_s, s, p, u) already at hand.
StateVector DerivativesFrom(const PlantEval& e, const ContinuousState& s, const PlantParams& p,
                            const PlantInputs& u);
/// The part of DerivativesFrom(e, s, p, u) the inputs reach: the angular acceleration and the
/// vehicle model's states (the model's Derivatives; its contract in dynamics/vehicle_model.hpp),
/// zero elsewhere. Everything else DerivativesFrom forms reads only e and s.
StateVector InputDerivativesFrom(const PlantEval& e, const ContinuousState& s, const PlantParams& p,
                                 const PlantInputs& u);

/// One classical fourth-order Runge-Kutta step of size h_s from t_s, inputs held; the
/// quaternion is renormalised afterwards and the vehicle model's states projected (SLV: the
/// nozzle states onto their limits).
/// at_start, when given, is Evaluate(t_s, s, p, u): the first stage then reuses it (the
/// discrete tasks have just evaluated the same instant) instead of evaluating again.
void Rk4Step(double t_s, double h_s, const PlantParams& p, const PlantInputs& u, ContinuousState& s,
             const PlantEval* at_start = nullptr);

/// One step of Heun's second-order method (the explicit trapezoid: an Euler predictor to
/// t + h, then the mean of the two slopes), inputs held; renormalised and projected as Rk4Step,
/// at_start likewise. Two evaluations a step instead of four: with the first reused from the
/// discrete tasks, one evaluation of its own.
void HeunStep(double t_s, double h_s, const PlantParams& p, const PlantInputs& u,
              ContinuousState& s, const PlantEval* at_start = nullptr);

/// What the two-step method keeps from one step to the next: the slope at the last step's
/// start and that step's size. Not valid: the first step, or the step after a discontinuity
/// (a split at burn-out or cut-off, a state or a stage set by the flight's events).
struct StepHistory {
  StateVector dx_prev = StateVector::Zero();
  double h_prev_s = 0.0;
  bool valid = false;
  /// Where the inputs have changed since the last step (a thruster switched, a new nozzle
  /// command): the part of this step's first slope that the inputs reach, under the last
  /// step's inputs (InputDerivativesFrom). The step moves dx_prev by the difference of the
  /// slopes under the new inputs and these, so that its extrapolation carries the motion's
  /// change of slope and the inputs are held over the step as in the one-step methods (with
  /// their jump in it, a thruster would switch half a step early). Elsewhere the two slopes
  /// are the same and their difference +0.
  std::optional<StateVector> f_under_last_inputs;
};

/// One step of the two-step Adams-Bashforth method, with its variable-step form
///   x(t + h) = x + h [(1 + r/2) f(t) - r/2 f(t - h_prev)],  r = h / h_prev,
/// inputs held; renormalised and projected as Rk4Step, at_start likewise. Second order, like
/// Heun's, from one evaluation a step, f(t), which with at_start is the discrete tasks'
/// own: no evaluation of its own. Where the history is not valid, or the step is more than
/// twice the last (the slopes' difference over a short interval would be amplified), it takes
/// Heun's step instead. It leaves f(t) and h in the history for the next step.
void Ab2Step(double t_s, double h_s, const PlantParams& p, const PlantInputs& u, ContinuousState& s,
             StepHistory& history, const PlantEval* at_start = nullptr);

/// The plant's integration methods (simulation.integrator).
enum class Integrator { kRk4, kHeun, kAb2 };

/// One step of the chosen method. kAb2 without a history is Heun's step.
void IntegrationStep(Integrator method, double t_s, double h_s, const PlantParams& p,
                     const PlantInputs& u, ContinuousState& s, const PlantEval* at_start = nullptr,
                     StepHistory* history = nullptr);

/// The autopilot's airframe derivatives at the evaluated flight condition (e = Evaluate(..., u));
/// `held` are the previous ones (nullptr at the first), for a model whose schedule keeps them
/// in places (the original's, docs/deviations.md 8); nullopt for a model without controls.
std::optional<vehicle::AirframeDerivatives> ControlDerivatives(
    const PlantParams& p, const PlantEval& e, const PlantInputs& u,
    const vehicle::AirframeDerivatives* held);

/// What the nozzle steering needs of a model with a movable nozzle.
struct NozzleGeometry {
  double thrust_n = 0.0;   ///< the motor's thrust now
  double arm_m = 0.0;      ///< nozzle behind the centre of mass
  double limit_rad = 0.0;  ///< deflection limit
  double gain = 1.0;       ///< nozzle angle per unit command (the TVC gain)
};

/// The nozzle of stage `stage` at the evaluation e (of this model); nullopt for a model without
/// one (only the SLV's stages have one).
std::optional<NozzleGeometry> NozzleOf(const VehicleModel& m, const PlantEval& e, int stage);

/// The model-dependent recorded columns of an evaluation e = Evaluate(t_s, s, p, u).
VehicleTelemetry Telemetry(const PlantParams& p, const PlantEval& e, const ContinuousState& s,
                           const PlantInputs& u);

}  // namespace rocket6::dynamics
