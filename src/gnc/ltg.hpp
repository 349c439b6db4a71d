#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "gnc/orbit_plane.hpp"

namespace rocket6::gnc {

/// One stage that the linear tangent guidance steers. Times are on the guidance clock, which
/// starts when guidance is engaged (the first steered stage's ignition).
/// A stage burns from the previous stage's burn-out epoch (0 for the first) for burn_time_s,
/// then coasts until its own epoch, where the next stage ignites: zero thrust while time passes
/// (stage 2 of the SLV burns 50.51 s of a 51.5 s interval).
struct LtgStageParams {
  double exhaust_velocity_mps = 0.0;   ///< Isp g0
  double characteristic_time_s = 0.0;  ///< tau = mass at ignition / mass flow
  double burnout_epoch_s = 0.0;        ///< guidance-clock time by which the stage is spent
  /// The burn's length from ignition; 0 (or not less than the interval to burnout_epoch_s):
  /// burns until its epoch, no coast. The last guided stage's is not used: it is asked for the
  /// rest of the velocity to be gained, however long that takes.
  double burn_time_s = 0.0;
};

/// Insertion target: radius from Earth's centre, inertial speed and inertial flight path
/// angle (elevation of the inertial velocity above the local horizontal).
struct LtgTarget {
  double radius_m = 0.0;
  double speed_mps = 0.0;
  double flight_path_angle_rad = 0.0;
};

struct LtgParams {
  LtgTarget target;
  /// An orbit plane to be met at cut-off (guidance.target.inclination_deg): the corrector's
  /// triad is then the target plane's instead of the current trajectory plane's, so the
  /// cross-range range and velocity to go steer the vehicle out of its plane into the target's
  /// (the 3-D form of Zipfel 2014 Eq. 2). Without it LTG flies the plane it rises in.
  std::optional<OrbitPlaneTarget> plane;
  std::vector<LtgStageParams> stages;
  double gm_m3ps2 = 3.986004418e14;  ///< for the Keplerian predictor
  double ignition_delay_s = 0.1;     ///< before it, a new stage's tau is not measured
  double min_accel_mps2 = 3.0;       ///< below it, tau is not measured from the thrust
  /// |lambda_dot| limit: 0.03 rad/s, 2.6 times the largest demand measured on feasible targets
  /// (docs/scenarios.md, deviation 39); the original's lamd_limit is 0.01.
  double turn_rate_limit_radps = 0.03;
  int settle_cycles = 9;  ///< cycles before the first steering command
  /// With less time to go the steering parameters (lambda, lambda_dot, t_lambda) are frozen:
  /// the law is singular as tgo -> 0. Time to go and the velocity to be gained still update.
  /// 1 s (issue 29): the frozen steering's end game leaves a speed error that grows with the
  /// frozen time, 0.016-0.080 m/s at 2 s and 0.010-0.043 m/s at 1 s over issue 29's targets;
  /// at 0.5 s the law's singularity turns the vehicle beyond the envelope (azimuth 0 deg).
  double freeze_tgo_s = 1.0;
  /// The original's range to go: its radial and cross-range parts taken along ud and uy and
  /// added as if they were orthogonal, which they are not once the predicted cut-off point
  /// lies off the current trajectory plane (docs/deviations.md 35). rocket6 removes the
  /// down-range part by a projection instead.
  bool ltg_oblique_range_to_go = false;
  /// The original's thrust integrals: series in tb/tau with J's integer-division bug
  /// (docs/deviations.md 20), instead of the exact moments.
  bool ltg_series_integrals = false;
  /// The original's cut-off (docs/deviations.md 22): at the guidance cycle where less than ten
  /// integration steps are to go, with the steering recomputed to the end (no freeze: the
  /// steering is not frozen, whatever freeze_tgo_s says), and no command after it.
  bool ltg_cutoff_ten_steps = false;
  /// The original's stage model (docs/deviations.md 38): a stage burns until its burn-out
  /// epoch, so a coast before the next ignition counts as burn; burn_time_s is not used.
  bool ltg_coast_as_burn = false;

  /// Convergence: the time to go predicted at a cycle agrees with the previous cycle's less
  /// the time between them to within convergence_tgo_tol_s, for convergence_cycles cycles in
  /// a row (docs/outputs.md, "guidance", says why these figures).
  double convergence_tgo_tol_s = 0.01;
  int convergence_cycles = 10;
  /// A run whose turn rate sat on turn_rate_limit_radps for longer than this is warned of.
  double saturation_warning_s = 1.0;
};

/// How LTG's solution behaved, cycle by cycle, over the steered part of the flight (after the
/// settling cycles, while freeze_tgo_s or more are to go). Times on the guidance clock.
struct LtgConvergence {
  /// |tgo_k - (tgo_{k-1} - (t_k - t_{k-1}))| of the last cycle, s.
  double tgo_change_s = 0.0;
  int agreeing_cycles = 0;          ///< consecutive cycles with tgo_change_s within the tolerance
  bool converged = false;           ///< agreeing_cycles >= LtgParams::convergence_cycles
  double first_converged_s = -1.0;  ///< guidance-clock time of the first convergence; -1: never
  double last_converged_s = -1.0;   ///< of the latest cycle that was converged; -1: never
  /// Converged at the cycle where the steering froze (freeze_tgo_s); unset while not frozen.
  std::optional<bool> converged_when_frozen;
  int saturated_cycles = 0;  ///< cycles with the unlimited |lambda_dot| over turn_rate_limit
  double saturated_s = 0.0;  ///< and the time between those cycles and their predecessors
  double unlimited_turn_rate_radps = 0.0;       ///< |lambda_dot| before the limit, last cycle
  double max_unlimited_turn_rate_radps = 0.0;   ///< the largest |lambda_dot| before the limit
  double max_unlimited_turn_rate_time_s = 0.0;  ///< its guidance-clock time
  double last_cycle_s = 0.0;                    ///< guidance-clock time of the previous cycle
};

/// Guidance memory between cycles.
struct LtgState {
  bool initialized = false;
  int cycles = 0;
  Eigen::Vector3d v_go = Eigen::Vector3d::Zero();        ///< velocity to be gained, I
  Eigen::Vector3d r_grav = Eigen::Vector3d::Zero();      ///< gravity's share of the range to go
  Eigen::Vector3d r_bias = Eigen::Vector3d::Zero();      ///< predictor's bias of the range to go
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();      ///< thrust direction at t_lambda
  Eigen::Vector3d lambda_dot = Eigen::Vector3d::Zero();  ///< its turning rate, 1/s
  double t_lambda = 0.0;                                 ///< guidance-clock time of lambda
  Eigen::Vector3d r_d = Eigen::Vector3d::Zero();         ///< desired cut-off position (corrector)
  Eigen::Vector3d u_y = Eigen::Vector3d::Zero();  ///< -normal of the target plane (corrector)
  Eigen::Vector3d u_z = Eigen::Vector3d::Zero();  ///< down-range direction (corrector)
  double tgo = 0.0;                               ///< time to go to cut-off, s
  bool frozen = false;
  LtgConvergence convergence;
};

/// The thrust integrals of the remaining burn (from now, s = 0, to cut-off, s = tgo) of the
/// thrust acceleration a(s): L = int a, J = int a s, S = int a (tgo - s), Q = int a s (tgo - s),
/// H = int a s^2, P = int a s^2 (tgo - s) (Jaggers, "An Explicit Solution to the Exoatmospheric
/// Powered Flight Guidance and Trajectory Optimization Problem for Rocket Propelled Vehicles",
/// AIAA 77-1051; exact for a constant-flow motor, a = Vex / (tau - s), stage by stage).
struct ThrustIntegrals {
  double tgo = 0.0;
  double l = 0.0, j = 0.0, s = 0.0, q = 0.0, h = 0.0, p = 0.0;
};

/// Time to go and thrust integrals for velocity to be gained vgo_mps from guidance-clock time
/// t_s, the current stage's tau measured from the thrust acceleration accel_mps2 when that is
/// meaningful. Stages are used in turn until their velocity capability covers vgo; the last
/// stage is asked for the rest even beyond its fuel (tgo then exceeds its burn). A stage's
/// coast (burn_time_s shorter than its interval) adds to tgo with no thrust; t_s inside a coast
/// starts with the rest of it.
ThrustIntegrals ComputeThrustIntegrals(const LtgParams& p, double t_s, double accel_mps2,
                                       double vgo_mps);

/// One cycle of the convergence test: the time to go tgo_s predicted at guidance-clock time
/// t_s against tgo_prev_s, the previous cycle's (at cv.last_cycle_s), less the time between
/// them. A cycle not tracked (settling, or the steering frozen) only moves the clock.
void TrackConvergence(const LtgParams& p, double t_s, double tgo_prev_s, double tgo_s, bool tracked,
                      LtgConvergence& cv);

struct LtgOutput {
  bool steering = false;  ///< the steering law below is valid (false while settling)
  /// The steering law u(t) = unit(lambda + lambda_dot (t - t_lambda)), t on the guidance
  /// clock: explicit in time, so it can be evaluated at every control tick.
  Eigen::Vector3d lambda = Eigen::Vector3d::UnitX();
  Eigen::Vector3d lambda_dot = Eigen::Vector3d::Zero();
  double t_lambda = 0.0;
  double tgo_s = 0.0;
};

/// The commanded thrust direction (inertial axes) of a steering law at guidance-clock time t_s.
Eigen::Vector3d SteeringLaw(const LtgOutput& law, double t_s);

/// One guidance cycle (Zipfel 2014, "Orbital insertion of a three-stage solid booster", sec. 3;
/// MODELS.md 10.12): velocity to be gained updated by the sensed velocity increment since the
/// last cycle, time to go and thrust integrals, turning rate from the range to go
/// (predictor-corrector with a Keplerian gravity integral), unit thrust direction
/// u = unit(lambda + lambda_dot (t - t_lambda)). r, v: inertial state; dv_sensed_I: integral of
/// the specific force since the previous cycle; accel_mps2: current thrust acceleration.
LtgOutput LtgStep(const LtgParams& p, double t_s, const Eigen::Vector3d& r_I,
                  const Eigen::Vector3d& v_I, const Eigen::Vector3d& dv_sensed_I, double accel_mps2,
                  LtgState& state);

}  // namespace rocket6::gnc
