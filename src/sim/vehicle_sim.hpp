#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/sim_time.hpp"
#include "dynamics/plant.hpp"
#include "dynamics/state.hpp"
#include "env/turbulence.hpp"
#include "gnc/autopilot.hpp"
#include "gnc/gps.hpp"
#include "gnc/ins.hpp"
#include "gnc/kepler.hpp"
#include "gnc/ltg.hpp"
#include "gnc/rcs.hpp"
#include "gnc/star_tracker.hpp"
#include "sim/envelope.hpp"
#include "sim/observation.hpp"
#include "sim/scenario.hpp"

namespace rocket6::sim {

/// Something that happened during the run, with the time it happened (s): one event per
/// happening. Physical events found inside a step (burn-out, cut-off) carry their exact time;
/// sequence events and separations carry the step boundary at which they took effect. A
/// sequence entry fired by a happening the run names itself (a burn-out, the cut-off, a
/// separation it makes) is not a second event: it is that event's `sequence` (ClaimEvent).
struct Event {
  Event(std::string name_in, double time_s_in, std::optional<double> fuel_left_kg_in = {})
      : name(std::move(name_in)), time_s(time_s_in), fuel_left_kg(fuel_left_kg_in) {}
  std::string name;
  double time_s = 0.0;
  /// The fuel the active stage still had (kg), for a stage dropped while its motor burned.
  std::optional<double> fuel_left_kg;
  /// The name of the sequence entry this happening fired or that made it (empty: none).
  std::string sequence;
  /// The state at the event (after its effect), as the trajectory shows it.
  Observation state;
};

enum class RunStatus { kRunning, kCompleted, kFailed };

/// The state at boost engine cut-off and the orbit it starts, against the guidance target.
/// Errors are desired minus achieved, as the original reports them.
struct Insertion {
  double time_s = 0.0;
  double radius_m = 0.0;
  double inertial_speed_mps = 0.0;
  double flight_path_angle_deg = 0.0;             ///< inertial
  double geographic_flight_path_angle_deg = 0.0;  ///< of the velocity wrt Earth
  double radius_error_m = 0.0;
  double speed_error_mps = 0.0;
  double flight_path_angle_error_deg = 0.0;
  double altitude_m = 0.0;        ///< geodetic, of the cut-off point
  double perigee_radius_m = 0.0;  ///< of the osculating two-body orbit
  double apogee_radius_m = 0.0;
  double perigee_altitude_m = 0.0;  ///< geodetic altitude of the perigee point itself
  double apogee_altitude_m = 0.0;   ///< geodetic altitude of the apogee point itself
  /// The perigee lies below the ellipsoid; then impact is where and when the two-body
  /// trajectory (vacuum, point mass) meets it.
  bool suborbital = false;
  std::optional<gnc::Impact> impact;
  double inclination_deg = 0.0;
  // With a target plane (guidance.target.inclination_deg): its inclination minus the one
  // reached, and the ascending node reached: its Earth-fixed longitude at cut-off, and its
  // right ascension when the launch epoch is known (else NaN).
  double inclination_error_deg = 0.0;
  double node_longitude_deg = 0.0;
  double node_right_ascension_deg = 0.0;
  double fuel_remaining_kg = 0.0;
  // Navigation at cut-off: INS errors (computed minus true) and the GPS filter's one-sigma
  // position uncertainty after its last update (root of the sum of the three variances).
  double nav_position_error_m = 0.0;
  double nav_velocity_error_mps = 0.0;
  double nav_tilt_error_mrad = 0.0;
  double gps_position_sigma_m = 0.0;
  double gps_velocity_sigma_mps = 0.0;
  // The GPS filter's consistency over the run so far (NavConsistency): mean NEES of position
  // and of velocity (3 degrees of freedom each; NaN without a GPS update).
  double nav_nees_position = std::numeric_limits<double>::quiet_NaN();
  double nav_nees_velocity = std::numeric_limits<double>::quiet_NaN();
  double nav_nis = std::numeric_limits<double>::quiet_NaN();  ///< mean, 8 where consistent
  // The fractions of the per-axis errors inside 1, 2 and 3 of the filter's sigmas over the
  // run (68.3, 95.4, 99.7 % for a consistent filter; NaN without a GPS update).
  std::array<double, 3> nav_position_within = {std::numeric_limits<double>::quiet_NaN(),
                                               std::numeric_limits<double>::quiet_NaN(),
                                               std::numeric_limits<double>::quiet_NaN()};
  std::array<double, 3> nav_velocity_within = nav_position_within;
};

/// How the GPS filter's claimed uncertainty matches the INS's true error, sampled after each
/// update (Bar-Shalom, Li & Kirubarajan, Estimation with Applications to Tracking and
/// Navigation, sec. 5.4): the normalised estimation error squared e^T P^-1 e of position and
/// of velocity (3 degrees of freedom: a consistent filter averages 3), and per axis how often
/// the error lies inside 1, 2 and 3 of the filter's sigmas (68.3, 95.4, 99.7 %).
struct NavConsistency {
  int64_t samples = 0;
  double nees_position_sum = 0.0;
  double nees_velocity_sum = 0.0;
  double nis_sum = 0.0;  ///< the updates' normalised innovations squared (8 measurements)
  std::array<int64_t, 3> position_within{0, 0, 0};  ///< axis samples inside k sigma, k = 1..3
  std::array<int64_t, 3> velocity_within{0, 0, 0};
  void Add(const Eigen::Vector3d& dr_m, const Eigen::Vector3d& dv_mps, const Eigen::Matrix3d& p_rr,
           const Eigen::Matrix3d& p_vv);
};

/// What the RCS thrusters did in one stage, per axis (roll, pitch, yaw): counted inside the
/// flight from the moments applied, step by step.
struct RcsStageTally {
  std::array<int64_t, 3> pulses{0, 0, 0};          ///< firings: 0 -> +-1 or +-1 -> -+1
  std::array<double, 3> on_time_s{0.0, 0.0, 0.0};  ///< time with the axis' thrusters on
  /// Angular impulse |M| dt of the axis' moment (N m s): the model gives moments, not forces.
  std::array<double, 3> impulse_Nms{0.0, 0.0, 0.0};
  /// With thrusters as hardware (control.rcs.thrusters): the propellant each axis used (kg)
  /// and its shortest finished pulse (s; 0: none finished).
  std::array<double, 3> propellant_kg{0.0, 0.0, 0.0};
  std::array<double, 3> min_pulse_s{0.0, 0.0, 0.0};
  double PropellantKg() const { return propellant_kg[0] + propellant_kg[1] + propellant_kg[2]; }
};

/// How one stage was pointed while it burned, sampled each control tick: the nozzle's largest
/// deflection and rate (either axis), and the angle between the body axis and the thrust
/// direction commanded (guidance's, or the attitude hold's body axis).
struct PointingStageTally {
  double max_deflection_rad = 0.0;
  double max_deflection_rate_radps = 0.0;
  double pointing_error_sq_sum_rad2 = 0.0;
  double max_pointing_error_rad = 0.0;
  int64_t samples = 0;
};

/// Receives every recorded sample (trajectory file, in-memory buffer, ...).
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void Record(const Observation& o) = 0;
};

/// The discrete outputs of the control tasks, held between their ticks (shown in outputs).
struct ControlOutputs {
  gnc::AccelAutopilotOutput autopilot;
  gnc::RcsOutput rcs;
  vehicle::AirframeDerivatives derivatives;
};

/// How LTG's solution behaved over the run (summary.json "guidance"): its convergence and
/// turn-rate saturation cycle by cycle (gnc::LtgConvergence), and at the cut-off.
struct GuidanceReport {
  double start_time_s = 0.0;  ///< run time of the guidance clock's zero
  gnc::LtgConvergence ltg;
  /// Converged at the cut-off (at the cycle where the steering froze, if it froze first);
  /// unset while guidance has not decided a cut-off.
  std::optional<bool> converged_at_cutoff;
  bool saturation_warned = false;  ///< the saturation warning given (once, when it is due)
};

/// One vehicle flying one scenario. Step() is the only place where the models are wired.
class VehicleSim {
 public:
  /// A thrust termination's decay is over this many time constants after the cut-off.
  static constexpr double kTailOffTimeConstants = 10.0;
  /// scenario must outlive the simulation. recorder may be null.
  VehicleSim(const Scenario& scenario, Recorder* recorder);

  /// Advance by one integration step, in this fixed order:
  ///  1. events due at the current time: end time, ground impact, then the scenario's sequence
  ///     (staging, ignition, control modes, guidance start), strictly in order (CheckEvents);
  ///  then the discrete tasks on their own clocks, all on one evaluation of the plant at the
  ///  step's start (RunTasks):
  ///  2. navigation: the INS propagates on the true motion, then the GPS filter and the star
  ///     tracker correct it when due (RunNavigation);
  ///  3. guidance: linear tangent guidance on the navigation solution, which may schedule the
  ///     cut-off inside a coming step (RunGuidance);
  ///  4. turbulence: the gust models (RunTurbulence);
  ///  5. flight control: the acceleration autopilot -> nozzle commands (RunAutopilot), the RCS
  ///     switching errors and Schmitt triggers -> moments (RunRcs);
  ///  6. one integration step of the continuous state with the task outputs held; a burn-out or
  ///     the cut-off inside the step splits it at its exact instant (Integrate, Burnout, Cutoff);
  ///  7. recording, when the record clock is due at the new time (RecordIfDue).
  /// A state that becomes non-finite, or absurd (faster than the escape speed; below the ground
  /// faster than a circular orbit), ends the run as failed, at the last good state (Fail).
  void Step();
  /// Step until the run has ended.
  void RunToEnd();

  bool Done() const { return status_ != RunStatus::kRunning; }
  RunStatus status() const { return status_; }
  const std::string& failure_reason() const { return failure_reason_; }
  core::SimTime time() const { return time_; }
  int64_t steps() const { return steps_; }
  const dynamics::ContinuousState& state() const { return state_; }
  const FlightMode& mode() const { return mode_; }
  const std::vector<Event>& events() const { return events_; }
  /// What the run did that a user should know of (a stage dropped while burning), one line
  /// each; the command line prints them on stderr.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// LTG's convergence and saturation, once guidance has run a cycle.
  const std::optional<GuidanceReport>& guidance_report() const { return guidance_report_; }
  /// The insertion, once guidance has cut the engine off.
  const std::optional<Insertion>& insertion() const { return insertion_; }
  /// RCS thruster switchings per axis (roll, pitch, yaw) since the start.
  const std::array<int64_t, 3>& rcs_switch_count() const { return rcs_state_.switch_count; }
  /// The RCS work per stage (index = stage, 0 first), for the stages flown so far.
  const std::vector<RcsStageTally>& rcs_tally() const { return rcs_tally_; }
  const std::vector<PointingStageTally>& pointing_tally() const { return pointing_tally_; }
  Observation Observe() const;
  /// The plant evaluated at the current time and state under the inputs held now (commands,
  /// RCS moment, gust): what Observe shows, whole. For front ends that look inside a run; the
  /// step does not call it.
  dynamics::PlantEval EvaluatePlant() const;
  /// The navigation solution guidance and control fly on (the truth with an ideal INS).
  const gnc::NavSolution& nav() const { return nav_; }
  const gnc::Ins& ins() const { return ins_; }
  /// The flight envelope over the run so far (checked at every step's start).
  const EnvelopeMonitor& envelope() const { return envelope_; }
  /// The shortfall at the last stage's burn-out (desired minus achieved, as Insertion's errors),
  /// once that stage has burned out without a cut-off.
  const std::optional<Insertion>& last_burnout() const { return last_burnout_; }
  const std::optional<gnc::GpsReceiver>& gps() const { return gps_; }
  const NavConsistency& nav_consistency() const { return nav_consistency_; }
  /// Guidance's commanded thrust direction now (inertial axes), once it steers.
  std::optional<Eigen::Vector3d> GuidanceDirection_I() const;
  /// LTG's parameters as flown: the scenario's, with the epochs re-anchored at the ignitions
  /// under guidance.epochs_from_ignitions.
  const gnc::LtgParams& Ltg() const {
    if (ltg_anchored_) return *ltg_anchored_;
    return kick_phase_ ? *kick_ltg_ : scenario_.guidance.ltg;
  }
  /// An orbital mission's transfer: the ascent's cut-off against its target (the transfer
  /// orbit), once the kick's guidance has started; insertion() is then the kick's.
  const std::optional<Insertion>& transfer() const { return transfer_; }
  /// The kick's guidance flies (guidance.kick; start_kick_guidance).
  bool kick_phase() const { return kick_phase_; }
  /// When stage 1's gravity turn began to fly zero lift (control: gravity_turn), if it has.
  const std::optional<double>& zero_lift_time_s() const { return zero_lift_time_s_; }
  const std::optional<gnc::StarTracker>& star_tracker() const { return star_; }

 private:
  void CheckEvents();
  void ApplyAction(const EventAction& a);
  void RunTasks();
  void RunNavigation(const dynamics::PlantEval& e);
  void RunGuidance();
  void ReportGuidanceAtCutoff();
  /// The shut-down residual guidance anticipates: the kick's in its phase, else the ascent's.
  double CutoffLead() const {
    return kick_phase_ ? scenario_.guidance.kick->cutoff_lead_s : scenario_.guidance.cutoff_lead_s;
  }
  /// Under guidance.epochs_from_ignitions: the stage model's epochs held back while the next
  /// guided stage is not lit yet.
  void HoldStageModelForIgnition();
  /// The kick's guidance engaged now (start_kick_guidance).
  void StartKickGuidance();
  /// The navigated two-body time to the coming apogee (0 once it is past or for an open orbit).
  double TimeToApogeeS() const;
  void RunTurbulence(dynamics::PlantEval& e);
  void RunAutopilot(const dynamics::PlantEval& e);
  void RunRcs(const dynamics::PlantEval& e);
  /// The gravity turn's kick (the RCS's pitch command) and its switch to zero lift; true once
  /// it flies zero lift.
  bool UpdateGravityTurn(const dynamics::PlantEval& e);
  /// The gravity turn's acceleration commands under the nozzle (pitch, lateral; m/s^2): zero
  /// lift, and the launch plane held with a lateral load relief.
  std::pair<double, double> GravityTurnAccelCommands(const dynamics::PlantEval& e,
                                                     const vehicle::AirframeDerivatives& d) const;
  Eigen::Vector3d SensedDv() const;
  /// The tasks' evaluation made ready as the first stage of the integration step, or null when
  /// the inputs it was made under have changed since.
  const dynamics::PlantEval* TaskEvalAsFirstStage(const dynamics::PlantInputs& u);
  void Integrate();
  void Burnout(double t_s);
  void Cutoff(double t_s);
  void EndTailOff(double t_s);
  /// Ends the run as failed at last_good: the state became non-finite, or (absurd not empty)
  /// finite but absurd, as absurd says.
  void Fail(const dynamics::ContinuousState& last_good, const std::string& absurd = "");
  void RecordIfDue();
  /// Notes an event at t_s with the state at that instant (state_ must be the state at t_s).
  void AddEvent(std::string name, double t_s, std::optional<double> fuel_left_kg = {});
  /// The event (an index into events_) whose happening the sequence entry ev stands for, now
  /// that it fires: the one its action made (a separation, separate_stage), else the one its
  /// condition waited for (the burn-out, the cut-off or its thrust's decay) when that
  /// happened since the previous step boundary; none when it is its own happening.
  /// first_new: events_.size() before the entry's action.
  std::optional<std::size_t> ClaimedEvent(const EventSpec& ev, std::size_t first_new) const;
  /// Records the drop of the stages from the active one up to (excluding) stage_after (0-based),
  /// one stageN_separation event each, after the drop; fuel_left_kg: of the active stage's
  /// motor, when it still burned.
  void AddSeparations(int stage_before, int stage_after, std::optional<double> fuel_left_kg);
  /// The observation at time t_s of the current state.
  Observation ObserveAt(double t_s) const;
  /// Adds one step of the RCS moment held (dt_s) to the current stage's tally.
  void TallyRcs(double dt_s);
  void WatchEnvelope();
  /// Under control.nozzle_steering, while the motor burns and the law points the vehicle in
  /// pitch and yaw: the nozzle's commands from the law's attitude error (control_.autopilot);
  /// false where the nozzle does not steer.
  bool SteerByNozzle(const dynamics::PlantEval& e, gnc::RcsErrorLaw law,
                     const gnc::RcsErrorInputs& in, std::size_t stage);
  /// The state against the guidance target at t_s (an insertion when at cut-off).
  Insertion StateAgainstTarget(double t_s) const { return StateAgainstTarget(t_s, state_); }
  Insertion StateAgainstTarget(double t_s, const dynamics::ContinuousState& s) const;
  /// What the mode and the autopilot command the vehicle model.
  dynamics::VehicleCommands Commands() const;
  dynamics::PlantInputs Inputs() const;

  const Scenario& scenario_;
  Recorder* recorder_;
  core::Rate record_rate_;
  core::Rate control_rate_;
  core::SimTime time_;
  dynamics::ContinuousState state_;
  FlightMode mode_;
  std::size_t next_event_ = 0;
  double last_event_time_s_ = 0.0;
  gnc::AccelAutopilotState autopilot_state_;
  gnc::RcsState rcs_state_;
  std::vector<RcsStageTally> rcs_tally_;
  std::vector<PointingStageTally> pointing_tally_;
  gnc::RcsValveState valve_state_;  ///< the thrusters' valves (control.rcs.thrusters)
  gnc::NozzleSteeringState nozzle_state_;
  bool nozzle_steering_ = false;                   ///< the nozzle steered at the last control tick
  std::size_t nozzle_stage_ = 0;                   ///< the stage it steered
  std::optional<Eigen::Vector3d> nozzle_u_cmd_I_;  ///< guidance's direction it last flew to
  /// The thrust direction commanded at the last control tick (body axes), for the pointing
  /// tally; empty under a law without one.
  std::optional<Eigen::Vector3d> pointing_u_B_;
  ControlOutputs control_;
  bool have_derivatives_ = false;
  /// The original's lagging air data (PlantParams::air_data_lag_one_step).
  std::optional<double> previous_airspeed_mps_;
  double airspeed_lag_mps_ = 0.0;  ///< control_.derivatives holds a computed set
  std::optional<env::DrydenGust> dryden_;
  std::optional<env::MilDryden> mil_dryden_;
  Eigen::Vector3d v_gust_B_mps_ = Eigen::Vector3d::Zero();
  // The discrete tasks' evaluation of this step's start and the inputs it was made under; the
  // integration step's first stage reuses it unless the gust task has changed the air.
  dynamics::PlantEval task_eval_;
  dynamics::PlantInputs task_inputs_;
  // simulation.integrator ab2: the last step's slope and size, and the state and inputs it
  // left: an event that has changed the state or the motor since ends the history; the flight
  // software's new commands move its slope (VehicleSim::Integrate).
  dynamics::StepHistory step_history_;
  dynamics::StateVector x_after_step_ = dynamics::StateVector::Zero();
  dynamics::PlantInputs inputs_after_step_;
  core::Rate guidance_rate_;
  core::SimTime guidance_start_;
  gnc::LtgState ltg_state_;
  Eigen::Vector3d dv_at_last_guidance_ = Eigen::Vector3d::Zero();
  std::optional<gnc::LtgOutput> steering_;  ///< guidance's steering law, held
  /// The direction the RCS flies to under guidance.steering_bound (inertial), slewed toward
  /// the bounded command at most its rate a tick; empty until guidance steers.
  std::optional<Eigen::Vector3d> u_flown_I_;
  /// RunRcs's thrust-direction attitude error without the lead (rad, body), under guidance's law.
  std::optional<Eigen::Vector3d> thrust_direction_error_B_rad_;
  /// The thrust direction commanded and the air-relative velocity (body axes) of the last
  /// control tick: Observation::steer_angle_deg is the angle between them, formed only when a
  /// row is recorded (an atan2 a step otherwise).
  Eigen::Vector3d steer_u_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d steer_v_BA_B_ = Eigen::Vector3d::Zero();
  // The gravity turn: the pitch the kick starts from, the launch plane's normal (Earth-fixed)
  // and when it switched to zero lift.
  double kick_theta0_rad_ = 0.0;
  /// When the vehicle cleared the pad (control.gravity_turn.pad_clearance_m), once it has.
  std::optional<double> pad_clear_time_s_;
  double ignition_time_s_ = 0.0;                ///< of the active stage (its thrust curve's clock)
  int lit_stage_ = -1;                          ///< the last stage ignited (0-based; -1: none)
  std::optional<gnc::LtgParams> ltg_anchored_;  ///< guidance.epochs_from_ignitions
  /// The kick's guidance as flown (guidance.kick): its plane fixed at the ascent's.
  std::optional<gnc::LtgParams> kick_ltg_;
  Eigen::Vector3d launch_plane_n_E_ = Eigen::Vector3d::Zero();
  std::optional<double> zero_lift_time_s_;
  std::optional<GuidanceReport> guidance_report_;
  std::optional<double> cutoff_time_s_;  ///< scheduled cut-off inside a coming step
  // Thrust termination: the cut-off's instant while the thrust decays, and when the decay is
  // taken as over (then the insertion is measured).
  double tail_off_cutoff_s_ = -1.0;
  std::optional<double> tail_off_end_s_;
  std::optional<Insertion> insertion_;
  std::optional<Insertion> transfer_;
  bool kick_phase_ = false;
  std::optional<Insertion> last_burnout_;
  double burnout_time_s_ = 0.0;  // of the stage that burned out last
  // The events of the last burn-out and of the last end of thrust under guidance (the cut-off,
  // or its thrust's decay under a termination), for the sequence entries they fire.
  std::optional<std::size_t> burnout_event_;
  std::optional<std::size_t> thrust_end_event_;
  /// "stageN_separation" per stage, made at construction and moved into its event: a name
  /// longer than the short-string buffer would allocate in the step (test_no_alloc).
  std::vector<std::string> separation_names_;
  EnvelopeMonitor envelope_;
  gnc::Ins ins_;
  std::optional<gnc::GpsReceiver> gps_;
  NavConsistency nav_consistency_;
  // The INS's sensed velocity increment and time at the last GPS update (for the mean
  // specific force over the interval).
  Eigen::Vector3d dv_sensed_at_gps_ = Eigen::Vector3d::Zero();
  double gps_sensed_time_s_ = 0.0;
  double turned_at_gps_rad_ = 0.0;
  std::optional<gnc::StarTracker> star_;
  gnc::NavSolution nav_;
  bool nav_started_ = false;
  int64_t steps_ = 0;
  RunStatus status_ = RunStatus::kRunning;
  std::string failure_reason_;
  std::vector<Event> events_;
  std::vector<std::string> warnings_;
};

}  // namespace rocket6::sim
