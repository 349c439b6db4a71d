#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/sim_time.hpp"
#include "dynamics/plant.hpp"
#include "env/turbulence.hpp"
#include "frames/rotations.hpp"
#include "gnc/attitude_control.hpp"
#include "gnc/autopilot.hpp"
#include "gnc/gps.hpp"
#include "gnc/ins.hpp"
#include "gnc/ltg.hpp"
#include "gnc/nozzle_steering.hpp"
#include "gnc/rcs.hpp"
#include "gnc/star_tracker.hpp"
#include "sim/envelope.hpp"
#include "sim/sequencer.hpp"

namespace rocket6::sim {

/// The most runs a campaign may have (mc --runs, a deck's MONTE, Python's runs): 10^8, which
/// keeps a campaign's run indices and seeds' stream numbers well inside 32 bits' reach of a
/// job array and its runs.csv below ~100 GB.
inline constexpr int64_t kMaxCampaignRuns = 100000000;

/// Integration and recording settings. All periods are whole multiples of the step.
struct RunParams {
  core::SimTime step = core::SimTime::FromMicroseconds(1000);
  dynamics::Integrator integrator = dynamics::Integrator::kRk4;
  /// Default of record_period in seconds (simulation.record_period_s): 100000 us * 1e-6 is not
  /// the double nearest 0.1, so the reader takes this rather than record_period.Seconds().
  static constexpr double kDefaultRecordPeriodS = 0.1;
  core::SimTime record_period =
      core::SimTime::FromMicroseconds(static_cast<int64_t>(kDefaultRecordPeriodS * 1e6 + 0.5));
  core::SimTime end_time = core::SimTime::FromMicroseconds(0);
  bool stop_at_ground = true;  ///< end the run when the altitude first falls below zero
  uint64_t seed = 1;           ///< run seed: every random source derives its stream from it
};

/// Which frame the initial body rates are given relative to.
enum class RateFrame { kInertial, kEarth };

/// Initial state in the user's terms, converted to SI and radians.
struct InitialParams {
  double lat_rad = 0.0;  ///< geodetic
  double lon_rad = 0.0;
  double alt_m = 0.0;
  Eigen::Vector3d v_BE_D_mps = Eigen::Vector3d::Zero();  ///< velocity wrt Earth, NED
  /// Default of each Euler angle in the scenario's unit (initial.psi_deg, theta_deg, phi_deg).
  static constexpr double kDefaultEulerDeg = 0.0;
  /// Body wrt NED.
  frames::Euler321 euler_BD = {.psi_rad = kDefaultEulerDeg * core::kDegToRad,
                               .theta_rad = kDefaultEulerDeg * core::kDegToRad,
                               .phi_rad = kDefaultEulerDeg * core::kDegToRad};
  /// Default of each body rate in the scenario's unit (initial.body_rates_degps).
  static constexpr double kDefaultBodyRateDegps = 0.0;
  /// Body rates, body axes.
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Constant(kDefaultBodyRateDegps * core::kDegToRad);
  RateFrame rate_frame = RateFrame::kEarth;
};

/// The flight control tasks: acceleration autopilot (TVC) and RCS, on one clock.
struct ControlParams {
  core::SimTime period = core::SimTime::FromMicroseconds(1000);
  gnc::AccelAutopilotParams autopilot;
  gnc::SchmittTriggerParams rcs_trigger;
  double rcs_lead_time_s = 1.0;  ///< rate lead of the switching function (rcs_tau)
  /// The attitude hold on Euler-angle differences, as the original (docs/deviations.md 11).
  bool rcs_euler_angle_errors = false;
  /// The RCS thrusters as hardware (control.rcs.thrusters); off: moments switched in no time,
  /// as the original.
  gnc::RcsThrusterParams rcs_thrusters;
  /// The nozzle steers the burning stages in pitch and yaw where the RCS would
  /// (control.nozzle_steering); off: the paper's RCS-steered upper stages.
  gnc::NozzleSteeringParams nozzle_steering;

  /// Stage 1's gravity turn (control: gravity_turn; control.gravity_turn.*, docs/ascent.md).
  struct GravityTurn {
    /// Defaults in the scenario's units (docs/ascent.md has the measurements). The kick starts
    /// once the vehicle has left the pad (0.5 s, 2.4 m up; the model has no tower) and turns at
    /// 9 deg/s, which keeps the body rate under the 10 deg/s of a trajectory review (measured
    /// peak 9.0 deg/s): the SLV's 2.9 g of thrust leaves little time before the air thickens,
    /// and a kick from 1 s at 9 deg/s cannot turn it enough (its design falls to the 45 deg
    /// bound and the nozzle's take-over at 10 kPa peaks at 174 kPa deg). The plane hold's
    /// bandwidth is a tenth of the autopilot's slowest pole (about 1 rad/s at max q), and its
    /// lateral load relief keeps q-bar x sideslip well inside the 200 kPa deg of the
    /// structural goal.
    static constexpr double kDefaultKickStartS = 0.5;
    static constexpr double kDefaultKickRateDegps = 9.0;
    static constexpr double kDefaultPlaneHoldBandwidthRadps = 0.1;
    static constexpr double kDefaultQbarBetaMaxKpaDeg = 50.0;

    double kick_start_s = kDefaultKickStartS;
    double kick_rate_radps = kDefaultKickRateDegps * core::kDegToRad;
    /// The pitch the kick turns to; absent: designed before flight (sim/ascent_design.hpp).
    std::optional<double> kick_pitch_rad;
    /// A pad clearance phase: the vehicle rises vertically until it is this high above its
    /// launch altitude (m), and the kick starts then (not before kick_start_s). Absent: the
    /// kick starts at kick_start_s.
    std::optional<double> pad_clearance_m;
    bool hold_launch_plane = true;
    /// control.gravity_turn.optimise: the kick's start, rate and pitch and the staging coasts
    /// chosen before flight by an optimiser (sim/ascent_design.hpp, OptimiseAscent), from the
    /// default design, instead of the kick pitch alone. The flights it may take: at about 50 ms
    /// a flight, 120 take 6 s; on the SLV's ideal ascent 60 flights gain 4.97 kg of fuel and 181
    /// flights 5.09 kg over the default design (docs/ascent.md).
    static constexpr int kDefaultOptimiseMaxFlights = 120;
    bool optimise = false;
    int optimise_max_flights = kDefaultOptimiseMaxFlights;
    double plane_hold_bandwidth_radps = kDefaultPlaneHoldBandwidthRadps;
    double qbar_beta_max_pa_rad = kDefaultQbarBetaMaxKpaDeg * 1e3 * core::kDegToRad;
  } gravity_turn;
};

/// Ascent guidance (linear tangent guidance), a discrete task engaged by an event.
struct GuidanceParams {
  bool configured = false;
  core::SimTime period = core::SimTime::FromMicroseconds(10000);
  gnc::LtgParams ltg;
  /// The attitude control's limit on the thrust direction's angle from the air-relative
  /// velocity (guidance.aero_steering_limit).
  gnc::AeroSteeringLimit aero_limit;
  /// The continuous bound on the same angle, with its slew-rate limit
  /// (guidance.steering_bound; docs/deviations.md 41).
  gnc::SteeringBound steering_bound;
  /// A cut-off farther from the target than this has not reached it (guidance.tolerance):
  /// LTG may cut off at the end of its fuel with the target still far away. The defaults are
  /// about ten times the spread of a full-error campaign (100 runs of slv_insertion.yaml at the
  /// fast setting: sigma 2.10 m, 0.32 m/s, 0.0011 deg, 0.0007 deg in a target plane; largest
  /// 5.5 m, 0.92 m/s, 0.0047 deg, 0.0025 deg), far below the misses of a guidance that ran out
  /// of turning or fuel (hundreds of metres); the two angles are 2.3 m/s of velocity direction
  /// at 6.6 km/s, as the speed's 2 m/s (docs/scenarios.md, docs/deviations.md 42).
  struct Tolerance {
    double radius_m = 25.0;
    double speed_mps = 2.0;
    double flight_path_angle_deg = 0.02;
    double inclination_deg = 0.02;  ///< with a target plane (guidance.target.inclination_deg)
  } tolerance;
  /// Cut off this long before LTG's time to go is used up: a thrust termination's residual
  /// impulse, F tau of an exponential decay of time constant tau, is what full thrust gives in
  /// tau (guidance.cutoff_lead_s; 0: cut off at LTG's time to go).
  double cutoff_lead_s = 0.0;
  /// The guided stages' epochs re-anchored at each ignition after guidance's start
  /// (guidance.epochs_from_ignitions): the ignited stage starts now on the guidance clock, and
  /// its epoch and the later ones move by as much. Off: the epochs as written (the original).
  bool epochs_from_ignitions = false;

  /// An orbital mission (guidance.target.circular_altitude_m with guidance.kick): the stages
  /// before the last fly ltg above to a transfer orbit whose apogee is the circular orbit's
  /// radius, designed so that the last stage (the kick) circularises there with its designed
  /// velocity gain; the kick's own LTG flies that burn (docs/orbit.md). Set by the mission step.
  struct Kick {
    gnc::LtgParams ltg;          ///< the kick's guidance: the circular orbit, the last stage
    double cutoff_lead_s = 0.0;  ///< the kick engine's shut-down residual, anticipated
    double burn_time_s = 0.0;    ///< the designed burn (its ignition is half of it before apogee)
    double delta_v_design_mps = 0.0;  ///< the kick's ideal velocity gain less the reserve
    double reserve_mps = 0.0;         ///< the ideal gain less the designed (reserve_mps or more)
    double transfer_perigee_radius_m = 0.0;  ///< of the designed transfer orbit
  };
  std::optional<Kick> kick;
};

/// The first stage (0-based) that the ascent guidance (GuidanceParams::ltg) steers: its stages
/// are the stack's last ones, but for the kick stage of an orbital mission.
inline int FirstGuidedStage(int stage_count, const GuidanceParams& g) {
  return stage_count - static_cast<int>(g.ltg.stages.size()) - (g.kick ? 1 : 0);
}

/// Navigation: the INS, corrected by the GPS filter and the star tracker. Guidance, the
/// autopilots and the RCS fly on its solution; the sequencer's conditions (time, burn-out,
/// cut-off) and the recorded trajectory are the truth.
struct NavigationParams {
  gnc::InsParams ins;  ///< ideal by default: the solution is the truth
  gnc::GpsParams gps;
  gnc::StarTrackerParams star_tracker;
};

enum class TurbulenceModel { kNone, kDryden, kMilDryden };

/// Atmospheric turbulence, a discrete task on its own clock and random stream.
struct TurbulenceParams {
  TurbulenceModel model = TurbulenceModel::kNone;
  env::DrydenGustParams dryden;
  env::MilDrydenParams mil;
};

/// A validated scenario: everything one run needs, immutable during the run.
/// What the trajectory records (record.columns): names of columns and of column groups
/// (output::kColumnGroups), each with where the scenario wrote it; "all" records every column.
/// Resolved and checked by output::SelectColumns.
struct RecordParams {
  std::vector<std::pair<std::string, core::InputLocation>> columns;
};

/// What the ascent design found before flight (sim/ascent_design.hpp), for summary.json.
struct AscentDesignReport {
  double kick_pitch_rad = 0.0;  ///< the pitch the gravity turn's kick turns to
  /// In the design flight at stage-2 ignition: the elevation of guidance's first thrust
  /// direction above that of the air-relative velocity (the design's zero), and q-bar there.
  double staging_steer_angle_rad = 0.0;
  double staging_qbar_pa = 0.0;
  /// Stage 1 of the design flight: its peaks of q-bar x total alpha (Pa rad) and of total alpha
  /// while q-bar >= 1 kPa, and when the gravity turn began to fly zero lift.
  double stage1_qbar_alpha_max_parad = 0.0;
  double stage1_alpha_max_rad = 0.0;
  double zero_lift_time_s = 0.0;
  double fuel_left_kg = 0.0;  ///< at the design flight's insertion (its merit)
  int flights = 0;            ///< pre-flight flights the design took
  bool converged = false;     ///< the design flight inserts inside the tolerances and envelope
  std::string note;           ///< why not, when not

  /// The coast between a stage's burn-out and the next one's ignition: the sequence's entries
  /// from the burn-out to the ignition (sequence indices), whose delays add up to it.
  struct Coast {
    int ignite_stage = 0;             ///< 1-based: the stage lit at its end
    std::vector<std::size_t> events;  ///< the sequence entries whose delays make it up
    std::vector<double> delays_s;     ///< their delays as flown (value_s)
    double written_s = 0.0;           ///< the coast as the scenario wrote it
    double coast_s = 0.0;             ///< as flown
  };
  /// With control.gravity_turn.optimise: what the optimiser chose, and the default design it
  /// started from (the comparison summary.json reports).
  struct Optimised {
    double kick_start_s = 0.0;
    double kick_rate_radps = 0.0;
    std::vector<Coast> coasts;
    double default_kick_pitch_rad = 0.0;
    double default_fuel_left_kg = 0.0;
    bool default_converged = false;
    int default_flights = 0;
    int flights = 0;  ///< the optimiser's own flights (after the default design's)
  };
  std::optional<Optimised> optimised;
};

struct Scenario {
  std::string name;
  std::string description;
  RunParams run;
  RecordParams record;
  InitialParams initial;
  dynamics::PlantParams plant;
  ControlParams control;
  GuidanceParams guidance;
  NavigationParams navigation;
  TurbulenceParams turbulence;
  EnvelopeLimits envelope;  ///< what the run is checked against (sim/envelope.hpp)
  /// Said before the flight (the mission step's feasibility estimate, sim/mission.hpp).
  std::vector<std::string> preflight_warnings;
  /// The gravity turn's design, when the mission step made one.
  std::optional<AscentDesignReport> ascent_design;
  FlightMode initial_mode;          ///< mode at t = 0
  std::vector<EventSpec> sequence;  ///< events, tested strictly in order
};

/// The continuous state at t = 0 from the scenario's initial conditions.
dynamics::ContinuousState InitialState(const Scenario& s);

}  // namespace rocket6::sim
