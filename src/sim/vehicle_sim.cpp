#include "sim/vehicle_sim.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "core/constants.hpp"
#include "core/random.hpp"
#include "dynamics/plant.hpp"
#include "frames/geodetic.hpp"
#include "gnc/attitude_control.hpp"
#include "gnc/kepler.hpp"

namespace rocket6::sim {
namespace {

// The RCS law of a control mode.
gnc::RcsErrorLaw RcsLawOf(FlightControl control, bool have_steering) {
  switch (control) {
    case FlightControl::kNone:
      return gnc::RcsErrorLaw::kOff;
    case FlightControl::kRcsAttitude:
      return gnc::RcsErrorLaw::kAttitudeHold;
    case FlightControl::kTvcAcceleration:
      return gnc::RcsErrorLaw::kRollHold;
    case FlightControl::kRcsThrustDirection:
      // Until guidance has converged: hold the commanded attitude.
      return have_steering ? gnc::RcsErrorLaw::kThrustDirection : gnc::RcsErrorLaw::kAttitudeHold;
    case FlightControl::kGravityTurn:
      return gnc::RcsErrorLaw::kAttitudeHold;  // the kick's (RunRcs: roll only under zero lift)
    case FlightControl::kRcsHorizontal:
      return gnc::RcsErrorLaw::kAttitudeHold;  // the attitude command follows the horizon
  }
  return gnc::RcsErrorLaw::kOff;
}

// The coast's turn to the horizon (control: rcs_horizontal): 1 deg/s, half the star tracker's
// tracking rate (navigation.star_tracker.max_rate_degps, 2 deg/s), so that it keeps its fixes
// through the turn; the coast to a kick's apogee lasts minutes, the turn (under 20 deg) 20 s.
constexpr double kHorizonSlewRateDegps = 1.0;

}  // namespace

VehicleSim::VehicleSim(const Scenario& scenario, Recorder* recorder)
    : scenario_(scenario),
      recorder_(recorder),
      record_rate_{scenario.run.record_period, core::SimTime{0}},
      control_rate_{scenario.control.period, core::SimTime{0}},
      time_{0},
      state_(InitialState(scenario)),
      mode_(scenario.initial_mode),
      guidance_rate_{scenario.guidance.period, core::SimTime{0}},
      envelope_(scenario.envelope),
      ins_(scenario.navigation.ins, scenario.plant.earth, scenario.run.seed) {
  lit_stage_ = mode_.engine_on ? mode_.stage : -1;
  // What the mission step found before the flight (a target the stack may not reach).
  warnings_ = scenario.preflight_warnings;
  if (scenario.navigation.gps.enabled) {
    gnc::GpsParams gps = scenario.navigation.gps;
    gps.earth_radius_m = scenario.plant.earth.semi_major_axis_m;
    gps_.emplace(gps, scenario.run.seed);
  }
  if (scenario.navigation.star_tracker.enabled) {
    star_.emplace(scenario.navigation.star_tracker, scenario.run.seed);
  }
  {
    // The navigation solution at t = 0, so that everything before the first task sees it.
    const auto e = dynamics::Evaluate(0.0, state_, scenario.plant, Inputs());
    RunNavigation(e);
  }
  switch (scenario.turbulence.model) {
    case TurbulenceModel::kDryden:
      dryden_.emplace(scenario.turbulence.dryden,
                      core::StreamSeed(scenario.run.seed, "turbulence.dryden"));
      break;
    case TurbulenceModel::kMilDryden:
      mil_dryden_.emplace(scenario.turbulence.mil,
                          core::StreamSeed(scenario.run.seed, "turbulence.mil_dryden"));
      break;
    case TurbulenceModel::kNone:
      break;
  }
  // Every sequence event, the burn-outs, separations, cut-off and the end: reserved so that the
  // step never allocates.
  const int stage_count = dynamics::StageCount(scenario.plant.vehicle);
  events_.reserve(scenario.sequence.size() + 2 * static_cast<std::size_t>(stage_count) + 8);
  for (int k = 0; k < stage_count; ++k) {
    separation_names_.push_back(fmt::format("stage{}_separation", k + 1));
  }
  rcs_tally_.resize(std::max(1, dynamics::StageCount(scenario.plant.vehicle)));
  // The stage model guidance re-anchors at the ignitions, copied now (no allocation in flight).
  if (scenario.guidance.epochs_from_ignitions) ltg_anchored_ = scenario.guidance.ltg;
  if (scenario.guidance.kick) kick_ltg_ = scenario.guidance.kick->ltg;
  pointing_tally_.resize(rcs_tally_.size());
  {
    // The launch plane: the vertical plane through the site along the launch heading, which
    // passes through the Earth's centre (a great circle), Earth-fixed.
    const auto& in = scenario.initial;
    const Eigen::Vector3d r_E =
        frames::GeodeticToEcef({in.lat_rad, in.lon_rad, in.alt_m}, scenario.plant.earth);
    const Eigen::Vector3d h_D(std::cos(in.euler_BD.psi_rad), std::sin(in.euler_BD.psi_rad), 0.0);
    const Eigen::Vector3d h_E = frames::T_DE(in.lat_rad, in.lon_rad).transpose() * h_D;
    launch_plane_n_E_ = r_E.cross(h_E).normalized();
    kick_theta0_rad_ = mode_.attitude_cmd.theta_rad;
  }
  AddEvent("start", 0.0);
  RecordIfDue();
}

std::optional<Eigen::Vector3d> VehicleSim::GuidanceDirection_I() const {
  if (!steering_) return std::nullopt;
  return gnc::SteeringLaw(*steering_, (time_ - guidance_start_).Seconds());
}

dynamics::VehicleCommands VehicleSim::Commands() const {
  dynamics::VehicleCommands c;
  c.stage = mode_.stage;
  c.burning = mode_.engine_on && !mode_.burned_out;
  c.pitch_cmd_rad = control_.autopilot.delta_pitch_rad;
  c.yaw_cmd_rad = control_.autopilot.delta_yaw_rad;
  c.cutoff_time_s = tail_off_end_s_ ? tail_off_cutoff_s_ : -1.0;
  c.ignition_time_s = ignition_time_s_;
  if (scenario_.control.rcs_thrusters.enabled && !rcs_tally_.empty()) {
    c.rcs_propellant_kg =
        rcs_tally_[std::min<std::size_t>(mode_.stage, rcs_tally_.size() - 1)].PropellantKg();
  }
  return c;
}

dynamics::PlantInputs VehicleSim::Inputs() const {
  dynamics::PlantInputs u;
  u.vehicle = Commands();
  u.m_rcs_B_Nm = control_.rcs.m_B_Nm;
  u.v_gust_B_mps = v_gust_B_mps_;
  u.airspeed_lag_mps = airspeed_lag_mps_;
  return u;
}

dynamics::PlantEval VehicleSim::EvaluatePlant() const {
  return dynamics::Evaluate(time_.Seconds(), state_, scenario_.plant, Inputs());
}

Observation VehicleSim::Observe() const { return ObserveAt(time_.Seconds()); }

void VehicleSim::AddEvent(std::string name, double t_s, std::optional<double> fuel_left_kg) {
  events_.emplace_back(std::move(name), t_s, fuel_left_kg);
  events_.back().state = ObserveAt(t_s);
}

void VehicleSim::AddSeparations(int stage_before, int stage_after,
                                std::optional<double> fuel_left_kg) {
  for (int k = stage_before; k < stage_after; ++k) {
    std::string& name = separation_names_[static_cast<std::size_t>(k)];
    // Moved once (a stage is dropped once); a second drop would only allocate a new name.
    AddEvent(name.empty() ? fmt::format("stage{}_separation", k + 1) : std::move(name),
             time_.Seconds(), k == stage_before ? fuel_left_kg : std::nullopt);
    name.clear();
  }
}

std::optional<std::size_t> VehicleSim::ClaimedEvent(const EventSpec& ev,
                                                    std::size_t first_new) const {
  // A separation the entry's action made (the only events an action adds): the entry is that
  // separation (of the last stage it dropped, when it dropped several).
  if (events_.size() > first_new) return events_.size() - 1;
  // The happening its condition waited for, when it fires at the first step boundary after
  // it: the entry is that happening's event. Later (the entries before it held it back), it
  // is a happening of its own, at its own time.
  std::optional<std::size_t> cause;
  switch (ev.kind) {
    case ConditionKind::kBurnout:
    case ConditionKind::kAfterBurnout:
      cause = burnout_event_;
      break;
    case ConditionKind::kBeco:
      cause = thrust_end_event_;
      break;
    default:
      break;
  }
  if (!cause || !events_[*cause].sequence.empty()) return std::nullopt;
  if (events_[*cause].time_s < (time_ - scenario_.run.step).Seconds()) return std::nullopt;
  return cause;
}

void VehicleSim::TallyRcs(double dt_s) {
  RcsStageTally& t = rcs_tally_[std::min<std::size_t>(mode_.stage, rcs_tally_.size() - 1)];
  for (int k = 0; k < 3; ++k) {
    if (control_.rcs.output[k] == 0) continue;
    t.on_time_s[k] += dt_s;
    t.impulse_Nms[k] += std::abs(control_.rcs.m_B_Nm[k]) * dt_s;
    if (scenario_.control.rcs_thrusters.enabled) {
      t.propellant_kg[k] +=
          gnc::RcsPropellantFlow(scenario_.control.rcs_thrusters, k, control_.rcs.m_B_Nm[k]) * dt_s;
    }
  }
}

Observation VehicleSim::ObserveAt(double t_s) const {
  Observation o = sim::Observe(t_s, state_, scenario_.plant, Inputs(), control_.rcs.output);
  const Eigen::Vector3d& dr = ins_.position_error_I();
  const Eigen::Vector3d& dv = ins_.velocity_error_I();
  const Eigen::Vector3d psi = ins_.tilt_I() * 1e3;
  o.nav_pos_err_m = dr.norm();
  o.nav_vel_err_mps = dv.norm();
  o.nav_tilt_err_mrad = psi.norm();
  o.nav_dx_m = dr.x(), o.nav_dy_m = dr.y(), o.nav_dz_m = dr.z();
  o.nav_dvx_mps = dv.x(), o.nav_dvy_mps = dv.y(), o.nav_dvz_mps = dv.z();
  o.nav_tilt_x_mrad = psi.x(), o.nav_tilt_y_mrad = psi.y(), o.nav_tilt_z_mrad = psi.z();
  if (gps_) {
    o.gps_updates = gps_->updates();
    if (const auto& u = gps_->last_update()) {
      o.gps_gdop = u->quadriga.gdop;
      double* sig[8] = {&o.gps_sig_x_m,     &o.gps_sig_y_m,      &o.gps_sig_z_m,
                        &o.gps_sig_vx_mps,  &o.gps_sig_vy_mps,   &o.gps_sig_vz_mps,
                        &o.gps_sig_clock_m, &o.gps_sig_drift_mps};
      double* res[8] = {&o.gps_res_pr1_m,   &o.gps_res_pr2_m,   &o.gps_res_pr3_m,
                        &o.gps_res_pr4_m,   &o.gps_res_rr1_mps, &o.gps_res_rr2_mps,
                        &o.gps_res_rr3_mps, &o.gps_res_rr4_mps};
      for (int k = 0; k < 8; ++k) {
        *sig[k] = u->sigma[k];
        *res[k] = u->residuals[k];
      }
    }
  }
  if (star_) o.star_fixes = star_->fixes();
  const Eigen::Vector3d& u = steer_u_B_;
  const Eigen::Vector3d& v = steer_v_BA_B_;
  const double steer_angle_rad = v.squaredNorm() > 0.0 && u.squaredNorm() > 0.0
                                     ? std::atan2(u.cross(v).norm(), u.dot(v))
                                     : 0.0;
  o.steer_angle_deg = steer_angle_rad * core::kRadToDeg;
  return o;
}

void VehicleSim::RunNavigation(const dynamics::PlantEval& e) {
  gnc::InsTruth truth;
  truth.t_s = time_.Seconds();
  truth.T_BI = e.T_BI;
  truth.w_BI_B = state_.w_BI_B();
  truth.f_sp_B = e.f_sp_B;
  truth.r_BI_I = state_.r_BI_I();
  truth.v_BI_I = state_.v_BI_I();
  if (!nav_started_) {
    ins_.Initialize(truth);
    nav_started_ = true;
  } else {
    ins_.Propagate(truth);
  }
  // The receiver's dynamics limit watches the antenna's specific force every step.
  if (gps_) gps_->SenseDynamics(truth.t_s, e.T_BI.transpose() * e.f_sp_B);
  if (gps_ && gps_->Due(time_)) {
    const gnc::NavSolution n = ins_.Solution();
    // What the INS sensed since the last update: the mean specific force, the body x axis.
    gnc::GpsReceiver::SensedMotion sensed;
    const Eigen::Vector3d dv_sensed = SensedDv();
    const double dt_s = time_.Seconds() - gps_sensed_time_s_;
    if (dt_s > 0.0) sensed.f_mean_I = (dv_sensed - dv_sensed_at_gps_) / dt_s;
    sensed.x_body_I = n.T_BI.row(0).transpose();
    sensed.rotation_rad = ins_.turned_rad() - turned_at_gps_rad_;
    dv_sensed_at_gps_ = dv_sensed;
    turned_at_gps_rad_ = ins_.turned_rad();
    gps_sensed_time_s_ = time_.Seconds();
    const auto rep = gps_->Update(time_, truth.r_BI_I, truth.v_BI_I, n.r_BI_I, n.v_BI_I, sensed);
    if (rep) {
      ins_.CorrectPositionVelocity(rep->estimate.head<3>(), rep->estimate.segment<3>(3));
      if (rep->accel_scale_estimate != 0.0) ins_.CorrectAccelScaleX(rep->accel_scale_estimate);
      if (scenario_.navigation.gps.tilt_states) ins_.CorrectTilt(rep->tilt_estimate_rad);
      const auto& p = gps_->covariance();
      nav_consistency_.Add(ins_.position_error_I(), ins_.velocity_error_I(),
                           p.topLeftCorner<3, 3>(), p.block<3, 3>(3, 3));
      nav_consistency_.nis_sum += rep->nis;
    }
  }
  if (star_ && star_->Due(time_, e.geodetic.alt_m)) {
    const auto fix = star_->Fix(time_, truth.r_BI_I, truth.T_BI, ins_.ComputedAttitude(truth.T_BI),
                                truth.w_BI_B.norm());
    if (fix) {
      ins_.CorrectTilt(fix->tilt_estimate_rad);
      // A filter that carries the tilt takes the fix's error for the tilt's from here on.
      if (gps_) gps_->TiltReset(time_, fix->tilt_covariance_rad2);
    }
  }
  nav_ = ins_.Solution();
}

void NavConsistency::Add(const Eigen::Vector3d& dr_m, const Eigen::Vector3d& dv_mps,
                         const Eigen::Matrix3d& p_rr, const Eigen::Matrix3d& p_vv) {
  ++samples;
  nees_position_sum += dr_m.dot(p_rr.ldlt().solve(dr_m));
  nees_velocity_sum += dv_mps.dot(p_vv.ldlt().solve(dv_mps));
  for (int a = 0; a < 3; ++a) {
    const double zr = std::abs(dr_m[a]) / std::sqrt(p_rr(a, a));
    const double zv = std::abs(dv_mps[a]) / std::sqrt(p_vv(a, a));
    for (int k = 0; k < 3; ++k) {
      position_within[k] += zr <= k + 1 ? 1 : 0;
      velocity_within[k] += zv <= k + 1 ? 1 : 0;
    }
  }
}

Eigen::Vector3d VehicleSim::SensedDv() const {
  return state_.dv_sensed_I() + ins_.sensed_dv_error_I();
}

void VehicleSim::RecordIfDue() {
  if (recorder_ != nullptr && record_rate_.Due(time_)) recorder_->Record(Observe());
}

void VehicleSim::ApplyAction(const EventAction& a) {
  const bool guidance_starts = a.start_guidance && !mode_.guidance_on;
  const int stage_before = mode_.stage;
  std::optional<double> fuel_left_kg;
  if ((a.ignite_stage || a.separate_stage) && mode_.engine_on && !mode_.burned_out) {
    // The sequence separates a stage whose motor still burns (a fixed timer shorter than the
    // burn): the fuel left goes with it (on its separation event). An anomaly, so the strings
    // it allocates do not matter.
    const double fuel_kg = dynamics::FuelRemainingKg(scenario_.plant.vehicle, state_, Commands());
    fuel_left_kg = fuel_kg;
    warnings_.push_back(fmt::format(
        "stage {} dropped at t = {:.4f} s while its motor still burned, {:.1f} kg of fuel left "
        "({})",
        mode_.stage + 1, time_.Seconds(), fuel_kg,
        a.ignite_stage ? fmt::format("stage {} lit", *a.ignite_stage) : std::string("separated")));
  }
  ApplyToMode(a, scenario_.plant.vehicle, mode_);
  // The effects on the simulation's own state.
  if (a.ignite_stage || a.separate_stage) {
    // A separated stage's successor coasts full (its fuel state from zero) until it is lit.
    dynamics::StartStage(scenario_.plant.vehicle, state_);
    autopilot_state_ = {};
  }
  if (a.ignite_stage) {
    ignition_time_s_ = time_.Seconds();
    lit_stage_ = *a.ignite_stage - 1;
  }
  if (a.ignite_stage && mode_.guidance_on && !guidance_starts &&
      scenario_.guidance.epochs_from_ignitions) {
    // The flight computer knows when it lit a stage: the guided stage model starts it now.
    // The guided stages are the stack's last ones, but for an orbital mission's kick
    // (FirstGuidedStage), which its own guidance steers.
    auto& st = ltg_anchored_->stages;
    const int stages = dynamics::StageCount(scenario_.plant.vehicle);
    const int first_guided =
        kick_phase_ ? stages - 1 : FirstGuidedStage(stages, scenario_.guidance);
    const int j = *a.ignite_stage - 1 - first_guided;
    if (j >= 1 && j < static_cast<int>(st.size())) {
      const double shift = (time_ - guidance_start_).Seconds() - st[j - 1].burnout_epoch_s;
      for (std::size_t k = static_cast<std::size_t>(j - 1); k < st.size(); ++k) {
        st[k].burnout_epoch_s += shift;
      }
    }
  }
  if (a.control) {
    autopilot_state_ = {};
    control_.autopilot = {};
  }
  if (a.control == FlightControl::kGravityTurn) kick_theta0_rad_ = mode_.attitude_cmd.theta_rad;
  if (a.hold_current_attitude) {
    // The attitude the navigation believes it has: that is what the RCS will hold.
    const auto e = dynamics::Evaluate(time_.Seconds(), state_, scenario_.plant, Inputs());
    mode_.attitude_cmd =
        frames::Euler321FromDcm(ins_.ComputedAttitude(e.T_BI) * e.T_DI.transpose());
  }
  if (a.start_kick_guidance && scenario_.guidance.kick && !kick_phase_) StartKickGuidance();
  if (guidance_starts) {
    // The guidance clock starts here; its cycles fall on this instant plus whole periods.
    guidance_start_ = time_;
    guidance_rate_.offset = time_;
    ltg_state_ = {};
    dv_at_last_guidance_ = SensedDv();
  }
  if (a.end_run) status_ = RunStatus::kCompleted;
  // The drop's event, with the state after the whole action (the next stage lit, its clock).
  AddSeparations(stage_before, mode_.stage, fuel_left_kg);
}

void VehicleSim::HoldStageModelForIgnition() {
  // The flight computer knows which stage it has lit: until it lights the next guided stage,
  // the stage model stays with the lit one (a burn longer than its nominal, the timers to the
  // next ignition longer than theirs), so that the lit stage's thrust is never taken for the
  // next one's (its tail-off's acceleration would be measured as the next stage's tau).
  auto& st = ltg_anchored_->stages;
  const int stages = dynamics::StageCount(scenario_.plant.vehicle);
  const int first = kick_phase_ ? stages - 1 : FirstGuidedStage(stages, scenario_.guidance);
  const int j = lit_stage_ - first;
  if (j < 0 || j + 1 >= static_cast<int>(st.size())) return;
  const double t_s = (time_ - guidance_start_).Seconds();
  const double late_s = t_s - st[static_cast<std::size_t>(j)].burnout_epoch_s;
  if (late_s <= 0.0) return;
  for (std::size_t k = static_cast<std::size_t>(j); k < st.size(); ++k) {
    st[k].burnout_epoch_s += late_s;
  }
}

void VehicleSim::StartKickGuidance() {
  // The ascent's cut-off is the transfer's insertion; guidance starts anew on the kick.
  transfer_ = std::move(insertion_);
  insertion_.reset();
  last_burnout_.reset();
  kick_phase_ = true;
  // A plane given by its inclination alone is the pass over the vehicle: the kick takes the
  // pass it is on (its velocity's northward part), which at the apogee may not be the launch's
  // (northbound at the site, southbound past the plane's northernmost point). A plane fixed by
  // its node stays fixed.
  if (kick_ltg_->plane && !kick_ltg_->plane->normal_I) {
    const Eigen::Vector3d u_r = nav_.r_BI_I.normalized();
    const Eigen::Vector3d north_I = Eigen::Vector3d::UnitZ() - u_r * u_r.z();
    kick_ltg_->plane->direction = north_I.dot(nav_.v_BI_I) >= 0.0
                                      ? gnc::PlaneDirection::kNorthbound
                                      : gnc::PlaneDirection::kSouthbound;
  }
  if (ltg_anchored_) *ltg_anchored_ = *kick_ltg_;
  mode_.guidance_on = true;
  mode_.beco = false;
  guidance_start_ = time_;
  guidance_rate_.offset = time_;
  ltg_state_ = {};
  steering_.reset();
  u_flown_I_.reset();
  guidance_report_.reset();
  dv_at_last_guidance_ = SensedDv();
}

double VehicleSim::TimeToApogeeS() const {
  const double gm = scenario_.plant.earth.gm_m3ps2;
  const gnc::OsculatingElements el = gnc::OsculatingOrbit(nav_.r_BI_I, nav_.v_BI_I, gm);
  if (el.eccentricity >= 1.0 || el.semi_major_axis_m <= 0.0) return 0.0;
  const double r = nav_.r_BI_I.norm();
  const double e = el.eccentricity;
  const double a = el.semi_major_axis_m;
  // The eccentric anomaly from r = a (1 - e cos E), its half-plane from the radial velocity.
  const double cos_e = std::clamp((1.0 - r / a) / std::max(e, 1e-12), -1.0, 1.0);
  const double rv = nav_.r_BI_I.dot(nav_.v_BI_I);
  if (rv <= 0.0) return 0.0;  // descending: the apogee is past
  const double ecc_anomaly = std::acos(cos_e);
  const double mean_anomaly = ecc_anomaly - e * std::sin(ecc_anomaly);
  const double n = std::sqrt(gm / (a * a * a));
  return (core::kPi - mean_anomaly) / n;
}

void VehicleSim::CheckEvents() {
  if (time_ >= scenario_.run.end_time) {
    AddEvent("end_time", time_.Seconds());
    status_ = RunStatus::kCompleted;
    return;
  }
  // Outside the ellipsoid, (x^2 + y^2) / a^2 + z^2 / b^2 > 1 (the Earth turns about z, which
  // leaves both terms as they are in inertial axes), the vehicle is above it: the geodetic
  // altitude is needed only within a margin of it (1e-6: some 3 m, far beyond rounding, so the
  // altitude decides every case it decided before).
  const auto& earth = scenario_.plant.earth;
  const Eigen::Vector3d& r_I = state_.r_BI_I();
  const double a = earth.semi_major_axis_m, b = a * (1.0 - earth.flattening);
  if (scenario_.run.stop_at_ground && time_.us > 0 &&
      (r_I.x() * r_I.x() + r_I.y() * r_I.y()) / (a * a) + r_I.z() * r_I.z() / (b * b) <
          1.0 + 1e-6) {
    const auto g = frames::EcefToGeodetic(frames::T_EI(time_.Seconds(), earth) * r_I, earth);
    if (g.alt_m < 0.0) {
      AddEvent("ground_impact", time_.Seconds());
      status_ = RunStatus::kCompleted;
      // Below the ground faster than a circular orbit there: no flight gets here, a diverged
      // integration does.
      const double r = state_.r_BI_I().norm();
      constexpr double kCircularFloorMps = 7.9e3;  // Earth's at its surface (weak-gravity tests)
      const double v_circular =
          std::max(kCircularFloorMps, std::sqrt(scenario_.plant.earth.gm_m3ps2 / r));
      if (state_.v_BI_I().norm() > v_circular) {
        status_ = RunStatus::kFailed;
        failure_reason_ = fmt::format(
            "state became absurd at t = {:.6f} s: below the ground (alt {:.3f} m) at |v_BI| {:.6g} "
            "m/s, beyond the circular orbital speed {:.6g} m/s there",
            time_.Seconds(), g.alt_m, state_.v_BI_I().norm(), v_circular);
        events_.back().name = "failed";
      }
      return;
    }
  }
  const auto& seq = scenario_.sequence;
  while (next_event_ < seq.size()) {
    const EventSpec& ev = seq[next_event_];
    bool fire = false;
    switch (ev.kind) {
      case ConditionKind::kTime:
        fire = time_ >= core::SimTime::FromSeconds(ev.value_s);
        break;
      case ConditionKind::kAfterPrevious:
        fire = time_ - core::SimTime::FromSeconds(last_event_time_s_) >=
               core::SimTime::FromSeconds(ev.value_s);
        break;
      case ConditionKind::kBurnout:
        fire = mode_.burned_out;
        break;
      case ConditionKind::kBeco:
        // After the thrust's decay, where the motor has one (the insertion is measured then).
        fire = mode_.beco && !tail_off_end_s_;
        break;
      case ConditionKind::kKickIgnition:
        fire = scenario_.guidance.kick &&
               TimeToApogeeS() <= 0.5 * scenario_.guidance.kick->burn_time_s;
        break;
      case ConditionKind::kAfterBurnout:
        fire = mode_.burned_out && time_ >= core::SimTime::FromSeconds(burnout_time_s_) +
                                                core::SimTime::FromSeconds(ev.value_s);
        break;
    }
    if (!fire) break;
    const std::size_t first_new = events_.size();
    ApplyAction(ev.action);
    // One event per happening: an entry that stands for a happening of the run names it.
    if (const std::optional<std::size_t> i = ClaimedEvent(ev, first_new)) {
      events_[*i].sequence = ev.name;
    } else {
      AddEvent(ev.name, time_.Seconds());
    }
    last_event_time_s_ = time_.Seconds();
    ++next_event_;
    if (Done()) return;
  }
}

void VehicleSim::RunGuidance() {
  if (!mode_.guidance_on || mode_.beco || !guidance_rate_.Due(time_)) return;
  // Guidance flies on the navigation solution and the INS's sensed velocity increments.
  const Eigen::Vector3d sensed = SensedDv();
  const Eigen::Vector3d dv = sensed - dv_at_last_guidance_;
  dv_at_last_guidance_ = sensed;
  if (ltg_anchored_) HoldStageModelForIgnition();
  const gnc::LtgOutput out = gnc::LtgStep(Ltg(), (time_ - guidance_start_).Seconds(), nav_.r_BI_I,
                                          nav_.v_BI_I, dv, nav_.f_sp_B.norm(), ltg_state_);
  if (out.steering) steering_ = out;
  if (!guidance_report_) guidance_report_.emplace().start_time_s = guidance_start_.Seconds();
  guidance_report_->ltg = ltg_state_.convergence;
  // Saturation is said when it has lasted long enough, cut-off or not (an unreachable target
  // may burn out without one).
  const auto& ltg_p = scenario_.guidance.ltg;
  if (!guidance_report_->saturation_warned &&
      ltg_state_.convergence.saturated_s > ltg_p.saturation_warning_s) {
    guidance_report_->saturation_warned = true;
    warnings_.push_back(fmt::format(
        "guidance's turn rate has sat on its limit guidance.turn_rate_limit_radps = {:g} rad/s "
        "for more than {:g} s at t = {:.2f} s: the solution asks for more turn than is flown "
        "(summary.json guidance.saturated_s says how long in all)",
        ltg_p.turn_rate_limit_radps, ltg_p.saturation_warning_s, time_.Seconds()));
  }
  // Cut-off before the next cycle: schedule it at its exact instant; the step that contains
  // it is split there.
  const bool burning = mode_.engine_on && !mode_.burned_out;
  if (scenario_.guidance.ltg.ltg_cutoff_ten_steps) {
    // The original's rule: cut-off at this cycle once less than ten integration steps are to
    // go (docs/deviations.md 22).
    if (burning && out.tgo_s < 10.0 * scenario_.run.step.Seconds()) {
      cutoff_time_s_ = time_.Seconds();
      ReportGuidanceAtCutoff();
    }
    return;
  }
  const double tgo_to_cutoff_s = out.tgo_s - CutoffLead();
  if (burning && out.steering && tgo_to_cutoff_s < scenario_.guidance.period.Seconds()) {
    cutoff_time_s_ = time_.Seconds() + std::max(tgo_to_cutoff_s, 0.0);
    ReportGuidanceAtCutoff();
  }
}

// Once, when guidance decides the cut-off: a solution that had not converged steered to a
// cut-off it may not have planned; the insertion's errors show how far, the warning says why.
void VehicleSim::ReportGuidanceAtCutoff() {
  GuidanceReport& g = *guidance_report_;
  if (g.converged_at_cutoff) return;
  const gnc::LtgConvergence& c = g.ltg;
  const auto& p = scenario_.guidance.ltg;
  g.converged_at_cutoff = c.converged_when_frozen.value_or(c.converged);
  if (!*g.converged_at_cutoff) {
    warnings_.push_back(fmt::format(
        "guidance had not converged at cut-off (t = {:.4f} s): its last time-to-go change was "
        "{:.4f} s against a tolerance of {:g} s for {} cycles; last converged {}",
        time_.Seconds(), c.tgo_change_s, p.convergence_tgo_tol_s, p.convergence_cycles,
        c.last_converged_s < 0.0
            ? std::string("never")
            : fmt::format("at t = {:.2f} s", g.start_time_s + c.last_converged_s)));
  }
}

void VehicleSim::Cutoff(double t_s) {
  mode_.engine_on = false;
  mode_.beco = true;
  cutoff_time_s_.reset();
  AddEvent(kick_phase_ ? "kick_cutoff" : "beco", t_s);
  thrust_end_event_ = events_.size() - 1;
  const double tau_s = dynamics::TerminationTimeConstant(scenario_.plant.vehicle, mode_.stage);
  if (tau_s > 0.0) {
    // A solid's cut-off vents the chamber: the thrust decays, and the insertion is the state
    // once it has (at kTailOffTimeConstants, with e^-10 = 4.5e-5 of the residual impulse
    // left unflown).
    tail_off_cutoff_s_ = t_s;
    tail_off_end_s_ = t_s + kTailOffTimeConstants * tau_s;
    return;
  }
  insertion_ = StateAgainstTarget(t_s);
}

void VehicleSim::EndTailOff(double t_s) {
  // The target is a state at the end of thrust, and guidance aimed at it cutoff_lead_s after
  // its cut-off (the residual, anticipated, as full thrust for that long). The coast since then
  // is in vacuum: the insertion is the coasting trajectory's state at that instant, two-body
  // back from now (0.3 s at 100 km: J2 moves it under a millimetre). Fuel is now's.
  const double t_ref = std::min(tail_off_cutoff_s_ + CutoffLead(), t_s);
  dynamics::ContinuousState s = state_;
  const gnc::OrbitState back = gnc::KeplerPropagate({state_.r_BI_I(), state_.v_BI_I()}, t_ref - t_s,
                                                    scenario_.plant.earth.gm_m3ps2);
  s.r_BI_I() = back.r_m;
  s.v_BI_I() = back.v_mps;
  tail_off_end_s_.reset();
  tail_off_cutoff_s_ = -1.0;
  insertion_ = StateAgainstTarget(t_ref, s);
  AddEvent("thrust_decayed", t_s);  // a short name: no allocation in the step (SSO)
  // A `beco: true` entry waits for the decay (CheckEvents): this is the happening it fires on.
  thrust_end_event_ = events_.size() - 1;
}

Insertion VehicleSim::StateAgainstTarget(double t_s, const dynamics::ContinuousState& s) const {
  const auto& plant = scenario_.plant;
  const auto& target = Ltg().target;
  const dynamics::PlantEval e = dynamics::Evaluate(t_s, s, plant, Inputs());
  const Eigen::Vector3d r = s.r_BI_I(), v = s.v_BI_I();
  Insertion in;
  in.time_s = t_s;
  in.radius_m = r.norm();
  in.inertial_speed_mps = v.norm();
  in.flight_path_angle_deg = std::asin(r.dot(v) / (r.norm() * v.norm())) * core::kRadToDeg;
  const Eigen::Vector3d& vd = e.v_BE_D;
  in.geographic_flight_path_angle_deg =
      std::atan2(-vd.z(), std::hypot(vd.x(), vd.y())) * core::kRadToDeg;
  in.radius_error_m = target.radius_m - in.radius_m;
  in.speed_error_mps = target.speed_mps - in.inertial_speed_mps;
  in.flight_path_angle_error_deg =
      target.flight_path_angle_rad * core::kRadToDeg - in.flight_path_angle_deg;
  in.altitude_m = e.geodetic.alt_m;
  // The osculating two-body orbit (point-mass GM), its apsides over the ellipsoid.
  const gnc::OrbitFigures orbit = gnc::OrbitFiguresOf(r, v, t_s, plant.earth);
  in.perigee_radius_m = orbit.elements.perigee_radius_m;
  in.apogee_radius_m = orbit.elements.apogee_radius_m;
  in.perigee_altitude_m = orbit.perigee_altitude_m;
  in.apogee_altitude_m = orbit.apogee_altitude_m;
  in.suborbital = orbit.suborbital;
  in.impact = orbit.impact;
  in.inclination_deg = orbit.elements.inclination_rad * core::kRadToDeg;
  if (const auto& plane = Ltg().plane) {
    in.inclination_error_deg = plane->inclination_rad * core::kRadToDeg - in.inclination_deg;
    const double node_I = gnc::AscendingNodeAngle(r, v);
    const auto wrap_deg = [](double a_rad) {
      return std::remainder(a_rad, 2.0 * std::numbers::pi) * core::kRadToDeg;
    };
    in.node_longitude_deg = wrap_deg(node_I - plant.earth.omega_radps * t_s);
    in.node_right_ascension_deg = plane->sidereal_angle_at_liftoff_rad
                                      ? wrap_deg(node_I + *plane->sidereal_angle_at_liftoff_rad)
                                      : std::numeric_limits<double>::quiet_NaN();
  }
  in.fuel_remaining_kg = dynamics::FuelRemainingKg(plant.vehicle, s, Commands());
  in.nav_position_error_m = ins_.position_error_I().norm();
  in.nav_velocity_error_mps = ins_.velocity_error_I().norm();
  in.nav_tilt_error_mrad = ins_.tilt_I().norm() * 1e3;
  if (gps_ && gps_->last_update()) {
    const auto& sig = gps_->last_update()->sigma;
    in.gps_position_sigma_m = sig.head<3>().norm();
    in.gps_velocity_sigma_mps = sig.segment<3>(3).norm();
  }
  if (nav_consistency_.samples > 0) {
    const auto n = static_cast<double>(nav_consistency_.samples);
    in.nav_nees_position = nav_consistency_.nees_position_sum / n;
    in.nav_nees_velocity = nav_consistency_.nees_velocity_sum / n;
    in.nav_nis = nav_consistency_.nis_sum / n;
    for (int k = 0; k < 3; ++k) {
      // Three axes per sample.
      in.nav_position_within[k] =
          static_cast<double>(nav_consistency_.position_within[k]) / (3.0 * n);
      in.nav_velocity_within[k] =
          static_cast<double>(nav_consistency_.velocity_within[k]) / (3.0 * n);
    }
  }
  return in;
}

void VehicleSim::RunTasks() {
  task_inputs_ = Inputs();
  // What the tasks read of the evaluation is what the derivatives read, but for the air-data
  // angles of the gust models, which are added when a gust is due.
  task_eval_ = dynamics::Evaluate(time_.Seconds(), state_, scenario_.plant, task_inputs_,
                                  dynamics::EvalPurpose::kDerivatives);
  if (scenario_.plant.air_data_lag_one_step) {
    // The change of the airspeed over the last step: what the original's air data lag by.
    const double v = task_eval_.air_data.v_BA_B.norm();
    if (previous_airspeed_mps_) airspeed_lag_mps_ = v - *previous_airspeed_mps_;
    previous_airspeed_mps_ = v;
  }
  WatchEnvelope();
  RunNavigation(task_eval_);  // INS, GPS, star tracker
  RunGuidance();
  RunTurbulence(task_eval_);
  // Flight control flies on the navigation solution: the INS's body rates, specific force and
  // attitude; air data (Mach, dynamic pressure) and the local level frame are the truth.
  if (control_rate_.Due(time_)) {
    RunAutopilot(task_eval_);
    RunRcs(task_eval_);
  }
}

void VehicleSim::WatchEnvelope() {
  // On the tasks' evaluation of the step's start: the envelope costs no evaluation of its own.
  // Sideslip from the air-relative velocity, which the SLV's evaluation leaves as NaN.
  const vehicle::AirData& a = task_eval_.air_data;
  EnvelopeSample in;
  in.t_s = time_.Seconds();
  in.dt_s = scenario_.run.step.Seconds();
  in.stage = mode_.stage;
  in.qbar_pa = a.qbar_pa;
  in.mach = a.mach;
  in.alpha_total_rad = a.alpha_total_rad;
  in.beta_rad =
      a.airspeed_mps > 0.0 ? std::asin(std::clamp(a.v_BA_B.y() / a.airspeed_mps, -1.0, 1.0)) : 0.0;
  in.f_sp_B_mps2 = task_eval_.f_sp_B;
  in.w_BI_B_radps = state_.w_BI_B();
  envelope_.Update(in);
}

void VehicleSim::RunTurbulence(dynamics::PlantEval& e) {
  const bool due = (dryden_ && scenario_.turbulence.dryden.rate.Due(time_)) ||
                   (mil_dryden_ && scenario_.turbulence.mil.rate.Due(time_));
  if (!due) return;
  vehicle::AddAirDataAngles(e.air_data);
  // The gust task sees the air data without its own previous gust (the mean flow).
  const double v = e.air_data.airspeed_mps;
  if (dryden_ && dryden_->Update(time_, v)) {
    v_gust_B_mps_ = env::DrydenGustInLoadFactorPlaneB(
        dryden_->gust_mps(), e.air_data.alpha_total_rad, e.air_data.phi_aero_rad);
  }
  if (mil_dryden_ && mil_dryden_->Update(time_, v, e.geodetic.alt_m)) {
    // Wind axes to body axes through alpha and beta of the air-relative velocity.
    const auto& a = e.air_data;
    const Eigen::Matrix3d T_BW = (Eigen::AngleAxisd(-a.alpha_rad, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(a.beta_rad, Eigen::Vector3d::UnitZ()))
                                     .toRotationMatrix();
    v_gust_B_mps_ = T_BW * mil_dryden_->gust_W_mps();
  }
}

bool VehicleSim::UpdateGravityTurn(const dynamics::PlantEval& e) {
  if (zero_lift_time_s_) return true;
  const auto& g = scenario_.control.gravity_turn;
  // The mission step designs the kick pitch when it is not given: a scenario flown without
  // the mission step (a test's) and without it does not kick.
  const double kick_pitch = g.kick_pitch_rad.value_or(kick_theta0_rad_);
  const double t = time_.Seconds();
  // The kick waits for the pad's clearance where there is one: the height above the launch
  // altitude (the true one: clearing the tower is geometry, not navigation).
  double kick_start_s = g.kick_start_s;
  if (g.pad_clearance_m) {
    if (!pad_clear_time_s_ && e.geodetic.alt_m - scenario_.initial.alt_m >= *g.pad_clearance_m) {
      pad_clear_time_s_ = t;
      AddEvent("pad_clear", t);
    }
    kick_start_s = pad_clear_time_s_ ? std::max(*pad_clear_time_s_, g.kick_start_s)
                                     : std::numeric_limits<double>::infinity();
  }
  const double theta =
      std::max(kick_theta0_rad_ - g.kick_rate_radps * std::max(t - kick_start_s, 0.0), kick_pitch);
  mode_.attitude_cmd.theta_rad = theta;
  // The kick is held until the (navigated) velocity wrt the Earth has turned down to it: from
  // there zero lift, with no angle of attack to take out. The RCS cannot hold an unstable
  // airframe at an angle of attack in thick air (with 12 deg at 32 kPa the SLV's pitched
  // away): from q-bar kZeroLiftLatestQbarPa the nozzle takes over whatever the kick's state.
  constexpr double kZeroLiftLatestQbarPa = 10e3;
  if (e.air_data.qbar_pa < kZeroLiftLatestQbarPa) {
    if (theta > kick_pitch || t < kick_start_s) return false;
    const Eigen::Vector3d v_BE_I =
        nav_.v_BI_I -
        Eigen::Vector3d(0.0, 0.0, scenario_.plant.earth.omega_radps).cross(nav_.r_BI_I);
    const Eigen::Vector3d v_D = e.T_DI * v_BE_I;
    if (std::atan2(-v_D.z(), std::hypot(v_D.x(), v_D.y())) > kick_pitch) return false;
  }
  zero_lift_time_s_ = t;
  autopilot_state_ = {};
  AddEvent("zero_lift", t);
  return true;
}

std::pair<double, double> VehicleSim::GravityTurnAccelCommands(
    const dynamics::PlantEval& e, const vehicle::AirframeDerivatives& d) const {
  const auto& g = scenario_.control.gravity_turn;
  if (!g.hold_launch_plane) return {0.0, 0.0};
  // Distance from the launch plane and the velocity wrt the Earth across it (navigated),
  // brought back by a critically damped second-order law of the plane hold's bandwidth.
  const Eigen::Matrix3d T_EI = frames::T_EI(time_.Seconds(), scenario_.plant.earth);
  const Eigen::Vector3d n_I = T_EI.transpose() * launch_plane_n_E_;
  const Eigen::Vector3d v_BE_I =
      nav_.v_BI_I - Eigen::Vector3d(0.0, 0.0, scenario_.plant.earth.omega_radps).cross(nav_.r_BI_I);
  const double w = g.plane_hold_bandwidth_radps;
  double a = -(2.0 * w * v_BE_I.dot(n_I) + w * w * nav_.r_BI_I.dot(n_I));
  // Load relief: no more side force than the sideslip q-bar x beta allows would give.
  const double q = e.air_data.qbar_pa;
  if (q > 0.0) {
    const double a_max = std::abs(d.dyb) * g.qbar_beta_max_pa_rad / q;
    a = std::clamp(a, -a_max, a_max);
  }
  const Eigen::Vector3d a_I = a * n_I;
  // The autopilots' commands: the specific force wanted along body y, and the normal
  // acceleration (positive up: minus the specific force along body z).
  const Eigen::Vector3d a_B = nav_.T_BI * a_I;
  return {-a_B.z(), a_B.y()};
}

void VehicleSim::RunAutopilot(const dynamics::PlantEval& e) {
  control_.autopilot = {};
  const bool burning = mode_.engine_on && !mode_.burned_out;
  const bool gravity_turn = mode_.control == FlightControl::kGravityTurn;
  if (gravity_turn && !(UpdateGravityTurn(e) && burning)) return;
  if (!gravity_turn && (mode_.control != FlightControl::kTvcAcceleration || !burning)) return;
  // Gains are scheduled with Mach and dynamic pressure on the slopes the vehicle model gives:
  // the SLV's at zero incidence, or the original's at the current alpha (docs/deviations.md 8),
  // which keep the previous slopes near the alpha limit.
  const auto d = dynamics::ControlDerivatives(scenario_.plant, e, task_inputs_,
                                              have_derivatives_ ? &control_.derivatives : nullptr);
  if (!d) return;  // a model without controls
  control_.derivatives = *d;
  have_derivatives_ = true;
  const auto [an, al] = gravity_turn
                            ? GravityTurnAccelCommands(e, control_.derivatives)
                            : std::pair{mode_.normal_accel_cmd_mps2, mode_.lateral_accel_cmd_mps2};
  control_.autopilot = gnc::AccelAutopilotStep(
      scenario_.control.autopilot, control_.derivatives, e.air_data.qbar_pa, e.v_BE_D.norm(),
      nav_.f_sp_B, nav_.w_BI_B, an, al, scenario_.control.period.Seconds(), autopilot_state_);
}

void VehicleSim::RunRcs(const dynamics::PlantEval& e) {
  if (mode_.control == FlightControl::kRcsHorizontal) {
    // Body x along the inertial velocity's horizontal part, wings level (the velocity the
    // navigation knows, in the local level frame): the command turns there from where the
    // event left it at kHorizonSlewRateDegps.
    const Eigen::Vector3d v_D = e.T_DI * nav_.v_BI_I;
    const double step_rad =
        kHorizonSlewRateDegps * core::kDegToRad * scenario_.control.period.Seconds();
    const auto toward = [step_rad](double from, double to) {
      return from + std::clamp(std::remainder(to - from, 2.0 * core::kPi), -step_rad, step_rad);
    };
    frames::Euler321& cmd = mode_.attitude_cmd;
    cmd = {.psi_rad = toward(cmd.psi_rad, std::atan2(v_D.y(), v_D.x())),
           .theta_rad = toward(cmd.theta_rad, 0.0),
           .phi_rad = toward(cmd.phi_rad, 0.0)};
  }
  gnc::RcsErrorLaw law = RcsLawOf(mode_.control, steering_.has_value());
  if (mode_.control == FlightControl::kGravityTurn && zero_lift_time_s_) {
    law = gnc::RcsErrorLaw::kRollHold;
  }
  gnc::RcsErrorInputs in;
  in.T_BD = nav_.T_BI * e.T_DI.transpose();
  in.w_BI_B = nav_.w_BI_B;
  in.attitude_cmd = mode_.attitude_cmd;
  in.lead_time_s = mode_.rcs_lead_time_s;
  in.euler_angle_errors = scenario_.control.rcs_euler_angle_errors;
  if (law == gnc::RcsErrorLaw::kThrustDirection) {
    // The steering law evaluated at this tick, held inside the aerodynamic cone (the air data
    // are the truth, as for the autopilot).
    in.u_B = nav_.T_BI * gnc::SteeringLaw(*steering_, (time_ - guidance_start_).Seconds());
    // The original zeroes guidance's command after cut-off (mguide 0): the RCS damps the rates.
    if (mode_.beco && scenario_.guidance.ltg.ltg_cutoff_ten_steps) in.u_B.setZero();
    const gnc::AeroSteeringLimit& limit = scenario_.guidance.aero_limit;
    if (limit.enabled) {
      in.u_B = gnc::LimitAngleToward(in.u_B, e.air_data.v_BA_B,
                                     gnc::AllowedAeroAngle(limit, e.air_data.qbar_pa));
    }
    const gnc::SteeringBound& bound = scenario_.guidance.steering_bound;
    if (bound.enabled && in.u_B.squaredNorm() > 0.0) {
      in.u_B = gnc::LimitAngleToward(in.u_B, e.air_data.v_BA_B,
                                     gnc::AllowedSteeringAngle(bound, e.air_data.qbar_pa));
      // The flown direction starts from the body axis the attitude hold left it at, and turns
      // toward the bounded command at most the slew rate.
      const Eigen::Matrix3d T_IB = nav_.T_BI.transpose();
      if (!u_flown_I_) u_flown_I_ = T_IB.col(0);
      u_flown_I_ = gnc::TurnToward(*u_flown_I_, T_IB * in.u_B,
                                   bound.slew_rate_max_radps * scenario_.control.period.Seconds());
      in.u_B = nav_.T_BI * *u_flown_I_;
    }
  } else {
    u_flown_I_.reset();
  }
  {
    // The thrust direction commanded: guidance's as flown, the attitude hold's body x axis, or
    // under the nozzle the body x axis itself.
    Eigen::Vector3d u_B = Eigen::Vector3d::UnitX();
    if (law == gnc::RcsErrorLaw::kThrustDirection) {
      u_B = in.u_B;
    } else if (law == gnc::RcsErrorLaw::kAttitudeHold) {
      u_B = (frames::DcmFromEuler321(mode_.attitude_cmd) * in.T_BD.transpose()).row(0).transpose();
    }
    pointing_u_B_.reset();
    if (law == gnc::RcsErrorLaw::kThrustDirection || law == gnc::RcsErrorLaw::kAttitudeHold) {
      if (u_B.squaredNorm() > 0.0) pointing_u_B_ = u_B.normalized();
    }
    steer_u_B_ = u_B;
    steer_v_BA_B_ = e.air_data.v_BA_B;
  }
  // Guidance's law forms its attitude error once, for the RCS here and the nozzle's steering.
  thrust_direction_error_B_rad_.reset();
  Eigen::Vector3d error_rad;
  if (law == gnc::RcsErrorLaw::kThrustDirection) {
    thrust_direction_error_B_rad_ = gnc::ThrustDirectionError(in);
    error_rad = *thrust_direction_error_B_rad_ - in.lead_time_s * in.w_BI_B;
  } else {
    error_rad = gnc::RcsSwitchingErrors(law, in);
  }
  const std::size_t stage = std::min<std::size_t>(mode_.stage, rcs_tally_.size() - 1);
  const bool burning = mode_.engine_on && !mode_.burned_out;
  if (burning && SteerByNozzle(e, law, in, stage)) {
    error_rad.y() = error_rad.z() = 0.0;  // the RCS keeps roll
  } else {
    nozzle_steering_ = false;
    nozzle_state_ = {};
  }
  if (burning) {
    PointingStageTally& p = pointing_tally_[stage];
    if (pointing_u_B_) {
      const Eigen::Vector3d& u = *pointing_u_B_;
      const double angle = std::atan2(Eigen::Vector3d::UnitX().cross(u).norm(), u.x());
      p.pointing_error_sq_sum_rad2 += angle * angle;
      p.max_pointing_error_rad = std::max(p.max_pointing_error_rad, angle);
      ++p.samples;
    }
    if (std::holds_alternative<dynamics::SlvModel>(scenario_.plant.vehicle)) {
      const auto& x = state_.x;
      constexpr int kN = dynamics::SlvModel::kNozzle;  // eta, eta', zeta, zeta'
      p.max_deflection_rad = std::max({p.max_deflection_rad, std::abs(x[kN]), std::abs(x[kN + 2])});
      p.max_deflection_rate_radps =
          std::max({p.max_deflection_rate_radps, std::abs(x[kN + 1]), std::abs(x[kN + 3])});
    }
  }
  gnc::RcsParams rcs;
  rcs.trigger = mode_.rcs_trigger;
  rcs.max_moment_Nm =
      Eigen::Vector3d(mode_.rcs_roll_moment_max_nm, mode_.rcs_pitch_yaw_moment_max_nm,
                      mode_.rcs_pitch_yaw_moment_max_nm);
  const gnc::RcsThrusterParams& thrusters = scenario_.control.rcs_thrusters;
  if (thrusters.enabled && thrusters.min_on_time_s > 0.0) {
    // The dead zone sized to the minimum impulse bit of each axis (gnc::MinimumImpulseBand).
    const Eigen::Vector3d j(e.mass.roll_moi_kgm2, e.mass.trans_moi_kgm2, e.mass.trans_moi_kgm2);
    for (int k = 0; k < 3; ++k) {
      if (j[k] > 0.0) {
        rcs.min_band_rad[k] = gnc::MinimumImpulseBand(
            mode_.rcs_lead_time_s, rcs.max_moment_Nm[k] / j[k], thrusters.min_on_time_s);
      }
    }
  }
  const std::array<int, 3> before = control_.rcs.output;
  control_.rcs = gnc::RcsUpdate(rcs, error_rad, rcs_state_);
  RcsStageTally& tally = rcs_tally_[stage];
  if (thrusters.enabled) {
    const gnc::RcsValveOutput v = gnc::RcsValves(thrusters, time_.us, scenario_.control.period.us,
                                                 control_.rcs.output, valve_state_);
    for (int k = 0; k < 3; ++k) {
      control_.rcs.output[k] = v.valve[k];
      control_.rcs.m_B_Nm[k] = v.valve[k] * rcs.max_moment_Nm[k];
      if (v.opened[k]) ++tally.pulses[k];
      if (v.ended_pulse_us[k] > 0) {
        const double w = 1e-6 * static_cast<double>(v.ended_pulse_us[k]);
        tally.min_pulse_s[k] = tally.min_pulse_s[k] > 0.0 ? std::min(tally.min_pulse_s[k], w) : w;
      }
    }
    return;
  }
  for (int k = 0; k < 3; ++k) {
    if (control_.rcs.output[k] != 0 && control_.rcs.output[k] != before[k]) ++tally.pulses[k];
  }
}

bool VehicleSim::SteerByNozzle(const dynamics::PlantEval& e, gnc::RcsErrorLaw law,
                               const gnc::RcsErrorInputs& in, std::size_t stage) {
  const gnc::NozzleSteeringParams& p = scenario_.control.nozzle_steering;
  if (!p.enabled) return false;
  if (law != gnc::RcsErrorLaw::kAttitudeHold && law != gnc::RcsErrorLaw::kThrustDirection) {
    return false;
  }
  const auto nozzle = dynamics::NozzleOf(scenario_.plant.vehicle, e, mode_.stage);
  if (!nozzle || !(nozzle->thrust_n > 0.0) || !(nozzle->arm_m > 0.0)) return false;
  // The attitude error itself: the law's switching error without its rate lead.
  gnc::RcsErrorInputs at = in;
  at.lead_time_s = 0.0;
  at.euler_angle_errors = false;
  gnc::NozzleSteeringInputs n;
  // Under guidance's law the lead-free error is the one RunRcs has just formed (the same
  // arithmetic: less 0 x rate, as a zero lead gives).
  n.error_B_rad = law == gnc::RcsErrorLaw::kThrustDirection && thrust_direction_error_B_rad_
                      ? Eigen::Vector3d(*thrust_direction_error_B_rad_ - 0.0 * at.w_BI_B)
                      : gnc::RcsSwitchingErrors(law, at);
  n.w_BI_B_radps = nav_.w_BI_B;
  n.thrust_n = nozzle->thrust_n;
  n.arm_m = nozzle->arm_m;
  n.trans_moi_kgm2 = e.mass.trans_moi_kgm2;
  n.limit_rad = nozzle->limit_rad;
  n.period_s = scenario_.control.period.Seconds();
  // The aerodynamic moment from the air data and the tables (the truth, as the autopilot's
  // derivatives are).
  n.m_aero_B_Nm = e.aero_loads.m_B_Nm;
  if (!nozzle_steering_ || nozzle_stage_ != stage) {
    nozzle_state_ = {};
    nozzle_u_cmd_I_.reset();
  }
  if (law == gnc::RcsErrorLaw::kThrustDirection && in.u_B.squaredNorm() > 0.0) {
    // Guidance's direction as flown turns smoothly (slewed): its rate is fed forward.
    const Eigen::Vector3d u_I = (nav_.T_BI.transpose() * in.u_B).normalized();
    if (nozzle_u_cmd_I_) n.w_cmd_B_radps = nav_.T_BI * (nozzle_u_cmd_I_->cross(u_I) / n.period_s);
    nozzle_u_cmd_I_ = u_I;
  } else {
    nozzle_u_cmd_I_.reset();
  }
  const gnc::NozzleSteeringOutput out = gnc::NozzleSteeringStep(p, n, nozzle_state_);
  control_.autopilot.delta_pitch_rad = out.eta_cmd_rad / nozzle->gain;
  control_.autopilot.delta_yaw_rad = out.zeta_cmd_rad / nozzle->gain;
  nozzle_steering_ = true;
  nozzle_stage_ = stage;
  return true;
}

const dynamics::PlantEval* VehicleSim::TaskEvalAsFirstStage(const dynamics::PlantInputs& u) {
  // Of the inputs, an evaluation reads the stage, the burning flag, the gust and the RCS moment
  // (the nozzle commands only enter the derivatives): the stage and the motor's must be those
  // it was made under, the RCS moment the tasks have just chosen is put in by SetRcsMoment, and
  // a gust the gust task has just drawn by EvaluateUnderNewGust (the air data and loads again).
  if (u.vehicle.stage != task_inputs_.vehicle.stage ||
      u.vehicle.burning != task_inputs_.vehicle.burning ||
      u.vehicle.cutoff_time_s != task_inputs_.vehicle.cutoff_time_s ||
      u.vehicle.ignition_time_s != task_inputs_.vehicle.ignition_time_s ||
      u.vehicle.rcs_propellant_kg != task_inputs_.vehicle.rcs_propellant_kg) {
    return nullptr;
  }
  if (u.v_gust_B_mps != task_inputs_.v_gust_B_mps) {
    dynamics::EvaluateUnderNewGust(task_eval_, state_, scenario_.plant, u,
                                   dynamics::EvalPurpose::kDerivatives);
    task_inputs_.v_gust_B_mps = u.v_gust_B_mps;
    return &task_eval_;
  }
  dynamics::SetRcsMoment(task_eval_, u.m_rcs_B_Nm);
  return &task_eval_;
}

void VehicleSim::Integrate() {
  const auto& plant = scenario_.plant;
  const double t_end = time_.Seconds() + scenario_.run.step.Seconds();
  double t = time_.Seconds();
  // The step's inputs (the tasks have just set them); a split below forms them again.
  dynamics::PlantInputs u = Inputs();
  // The tasks' evaluation serves as the first stage of the first (sub-)step, where it can.
  const dynamics::PlantEval* at_start = TaskEvalAsFirstStage(u);
  // The two-step method's last slope holds while nothing but the step has moved the state and
  // the stage and motor are those it was taken under.
  dynamics::StepHistory* history = nullptr;
  if (scenario_.run.integrator == dynamics::Integrator::kAb2) {
    history = &step_history_;
    const dynamics::PlantInputs& now = u;
    const dynamics::VehicleCommands& was = inputs_after_step_.vehicle;
    if (at_start == nullptr || state_.x != x_after_step_ || now.vehicle.stage != was.stage ||
        now.vehicle.burning != was.burning || now.vehicle.cutoff_time_s != was.cutoff_time_s ||
        now.vehicle.ignition_time_s != was.ignition_time_s) {
      step_history_.valid = false;
    } else if (step_history_.valid && (now.m_rcs_B_Nm != inputs_after_step_.m_rcs_B_Nm ||
                                       now.vehicle.pitch_cmd_rad != was.pitch_cmd_rad ||
                                       now.vehicle.yaw_cmd_rad != was.yaw_cmd_rad ||
                                       now.vehicle.rcs_propellant_kg != was.rcs_propellant_kg)) {
      // The flight software's commands have changed since the last step: the slope here under
      // the last step's (StepHistory::f_under_last_inputs).
      dynamics::SetRcsMoment(task_eval_, inputs_after_step_.m_rcs_B_Nm);
      step_history_.f_under_last_inputs =
          dynamics::InputDerivativesFrom(task_eval_, state_, plant, inputs_after_step_);
      dynamics::SetRcsMoment(task_eval_, now.m_rcs_B_Nm);
    }
  }
  // Discontinuities inside the step (burn-out, cut-off) split it at their exact instants, so
  // burn and cut-off times are not rounded to the step.
  while (true) {
    const double t_burnout =
        dynamics::BurnoutTime(plant.vehicle, t, state_, u.vehicle).value_or(t_end + 1.0);
    const double t_cut = u.vehicle.burning && cutoff_time_s_ ? *cutoff_time_s_ : t_end + 1.0;
    const double t_tail = tail_off_end_s_.value_or(t_end + 1.0);
    const double t_next = std::min({t_burnout, t_cut, t_tail});
    if (t_next >= t_end) {
      dynamics::IntegrationStep(scenario_.run.integrator, t, t_end - t, plant, u, state_, at_start,
                                history);
      if (history != nullptr) {
        x_after_step_ = state_.x;
        inputs_after_step_ = u;
      }
      return;
    }
    if (t_next > t) {
      dynamics::IntegrationStep(scenario_.run.integrator, t, t_next - t, plant, u, state_, at_start,
                                history);
    }
    at_start = nullptr;  // the inputs change at the split: the next sub-step evaluates afresh
    step_history_.valid = false;  // and the slopes before it are not the ones after
    t = std::max(t, t_next);
    if (t_tail <= std::min(t_cut, t_burnout)) {
      EndTailOff(t);
    } else if (t_cut <= t_burnout) {
      Cutoff(t);
    } else {
      Burnout(t);
    }
    u = Inputs();
  }
}

void VehicleSim::Burnout(double t_s) {
  dynamics::Burnout(scenario_.plant.vehicle, state_, Commands());
  mode_.burned_out = true;
  AddEvent(fmt::format("burnout_stage{}", mode_.stage + 1), t_s);
  burnout_event_ = events_.size() - 1;
  burnout_time_s_ = t_s;
  // The last stage burned out without a cut-off: what guidance still missed, for the outputs.
  if (scenario_.guidance.configured && !mode_.beco &&
      mode_.stage + 1 == dynamics::StageCount(scenario_.plant.vehicle)) {
    last_burnout_ = StateAgainstTarget(t_s);
  }
}

void VehicleSim::Step() {
  if (Done()) return;
  CheckEvents();  // 1. events
  if (Done()) return;
  RunTasks();  // 2.-5. navigation, guidance, turbulence, flight control
  const dynamics::ContinuousState last_good = state_;
  TallyRcs(scenario_.run.step.Seconds());  // the moments the step is flown with
  Integrate();                             // 6. one step, split at burn-out and cut-off
  time_ += scenario_.run.step;
  ++steps_;
  if (!state_.x.allFinite()) {
    Fail(last_good);
    return;
  }
  // Finite but absurd: faster than the escape speed, which an ascent to orbit stays far below
  // and a diverging integration passes within a few steps. It ends the run the same way. The
  // floor, above the fastest departure ever flown (New Horizons, 16.26 km/s), keeps a
  // scenario with a weak or no gravity field (a test's) from counting as absurd.
  constexpr double kAbsurdSpeedFloorMps = 16.6e3;
  const double v_escape_mps =
      std::max(kAbsurdSpeedFloorMps,
               std::sqrt(2.0 * scenario_.plant.earth.gm_m3ps2 / state_.r_BI_I().norm()));
  if (state_.v_BI_I().norm() > v_escape_mps) {
    Fail(last_good, fmt::format("|v_BI| {:.6g} m/s beyond the escape speed {:.6g} m/s",
                                state_.v_BI_I().norm(), v_escape_mps));
    return;
  }
  RecordIfDue();  // 7. recording
}

void VehicleSim::Fail(const dynamics::ContinuousState& last_good, const std::string& absurd) {
  // Say which part of the state went bad, and where the vehicle was one step before.
  using dynamics::ContinuousState;
  static constexpr dynamics::StatePart kBefore[] = {{ContinuousState::kR, 3, "position"},
                                                    {ContinuousState::kV, 3, "velocity"},
                                                    {ContinuousState::kQ, 4, "attitude quaternion"},
                                                    {ContinuousState::kW, 3, "body rates"}};
  static constexpr dynamics::StatePart kAfter[] = {{ContinuousState::kWind, 3, "smoothed wind"},
                                                   {ContinuousState::kDv, 3, "sensed velocity"}};
  std::string bad;
  const auto note = [&](std::span<const dynamics::StatePart> parts) {
    for (const auto& part : parts) {
      if (!state_.x.segment(part.first, part.size).allFinite()) {
        bad += bad.empty() ? part.name : std::string(", ") + part.name;
      }
    }
  };
  if (absurd.empty()) {
    note(kBefore);
    note(dynamics::ModelStateParts(scenario_.plant.vehicle));
    note(kAfter);
  }
  const auto g = frames::EcefToGeodetic(
      frames::T_EI(time_.Seconds() - scenario_.run.step.Seconds(), scenario_.plant.earth) *
          last_good.r_BI_I(),
      scenario_.plant.earth);
  const Eigen::Vector3d w = last_good.w_BI_B();
  status_ = RunStatus::kFailed;
  failure_reason_ = fmt::format(
      "state became {} at t = {:.6f} s ({}); last good state at t = {:.6f} s: alt {:.3f} "
      "m, |v_BI| {:.4f} m/s, body rates [{:.4g}, {:.4g}, {:.4g}] rad/s, fuel expended {:.3f} kg",
      absurd.empty() ? "non-finite" : "absurd", time_.Seconds(), absurd.empty() ? bad : absurd,
      time_.Seconds() - scenario_.run.step.Seconds(), g.alt_m, last_good.v_BI_I().norm(), w.x(),
      w.y(), w.z(), dynamics::FuelExpendedKg(scenario_.plant.vehicle, last_good));
  state_ = last_good;  // the outputs show the last finite state
  time_ = time_ - scenario_.run.step;
  AddEvent("failed", time_.Seconds());
}

void VehicleSim::RunToEnd() {
  while (!Done()) Step();
  // The final state is always in the record, even off the record clock.
  if (recorder_ != nullptr && status_ == RunStatus::kCompleted && !record_rate_.Due(time_)) {
    recorder_->Record(Observe());
  }
}

}  // namespace rocket6::sim
