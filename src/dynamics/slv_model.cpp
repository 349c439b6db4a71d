#include "dynamics/slv_model.hpp"

#include <cmath>
#include <variant>

#include "core/constants.hpp"
#include "dynamics/plant.hpp"

namespace rocket6::dynamics {

double TailOffFraction(const vehicle::StageParams& stage, double since_cutoff_s) {
  if (stage.termination_time_constant_s <= 0.0 || since_cutoff_s < 0.0) return 0.0;
  return stage.termination_impulse_scale *
         std::exp(-since_cutoff_s / stage.termination_time_constant_s);
}

double FlowFraction(const vehicle::StageParams& stage, double t_s, const VehicleCommands& c) {
  if (c.burning) return stage.ThrustFraction(t_s - c.ignition_time_s);
  // After a cut-off: the decay of what the motor gave then.
  return stage.ThrustFraction(c.cutoff_time_s - c.ignition_time_s) *
         TailOffFraction(stage, t_s - c.cutoff_time_s);
}

bool SlvModel::FlowFollowsFraction(const vehicle::StageParams& stage, const ContinuousState& s,
                                   const VehicleCommands& c) {
  if (c.burning) return stage.HasThrustCurve();
  return c.cutoff_time_s >= 0.0 && FuelExpended(s) < stage.fuel_mass_kg;
}

void SlvModel::Loads(const ContinuousState& s, const PlantInputs& u, PlantEval& e) const {
  const vehicle::SlvParams& slv = params;
  const vehicle::StageParams& stage = slv.stages[u.vehicle.stage];
  const bool burning = u.vehicle.burning;
  Eval& me = e.model.emplace<Eval>();
  e.mass = vehicle::StageMassProperties(stage, FuelExpended(s));
  if (u.vehicle.rcs_propellant_kg > 0.0) e.mass.mass_kg -= u.vehicle.rcs_propellant_kg;
  const double p = e.air.pressure_pa, p0 = slv.sea_level_pressure_pa;
  if (burning && !stage.HasThrustCurve()) {
    me.thrust_n = vehicle::StageThrust(stage, p, p0);
  } else if (FlowFollowsFraction(stage, s, u.vehicle)) {
    // A thrust curve, or the tail-off of a terminated motor while it has fuel (a cut-off at the
    // end of its fuel leaves it none to vent).
    me.flow_fraction = FlowFraction(stage, e.t_s, u.vehicle);
    me.thrust_n = vehicle::StageThrust(stage, p, p0, me.flow_fraction);
  } else {
    me.thrust_n = 0.0;
  }
  me.aero = vehicle::SlvAero(stage.aero, e.air_data, s.w_BI_B(), e.mass.xcg_m, stage.xcg_ref_m,
                             slv.ref_length_m, burning, slv.original, slv.aero_scale);
  const double qs = e.air_data.qbar_pa * slv.ref_area_m2;
  const double qsd = qs * slv.ref_length_m;
  const auto& c = me.aero;
  e.aero_loads.f_B_N = qs * Eigen::Vector3d(c.cx, c.cy, c.cz);
  e.aero_loads.m_B_Nm = qsd * Eigen::Vector3d(c.cl, c.cm, c.cn_yaw);
  // Only the first stage has a movable nozzle; the others' nozzle angles stay zero.
  // The ideal motor apart: the paper's arithmetic bit for bit (eta + 0.0 would turn a -0 into
  // +0) and no cross product on the hot path.
  if (!stage.Disturbed()) {
    const vehicle::Loads thrust =
        vehicle::NozzleLoads(me.thrust_n, EtaRad(s), ZetaRad(s),
                             stage.NozzleStation(slv.nozzle_station_m), e.mass.xcg_m);
    e.loads.f_B_N = e.aero_loads.f_B_N + thrust.f_B_N;
    e.m_without_rcs_B_Nm = e.aero_loads.m_B_Nm + thrust.m_B_Nm;
    return;
  }
  // The motor as built: its thrust line turned by the misalignment, its swirl's roll moment,
  // and the arm of every force on the axis about a centre of mass d off it: a force F at p has
  // the moment (p - c - d) x F about c + d, its moment about c less d x F.
  const vehicle::Loads thrust =
      vehicle::NozzleLoads(me.thrust_n, EtaRad(s) + stage.thrust_misalignment_pitch_rad,
                           ZetaRad(s) + stage.thrust_misalignment_yaw_rad,
                           stage.NozzleStation(slv.nozzle_station_m), e.mass.xcg_m);
  e.loads.f_B_N = e.aero_loads.f_B_N + thrust.f_B_N;
  const Eigen::Vector3d d_B(0.0, stage.cg_offset_y_m, stage.cg_offset_z_m);
  e.m_without_rcs_B_Nm = e.aero_loads.m_B_Nm + thrust.m_B_Nm - d_B.cross(e.loads.f_B_N);
  if (burning) e.m_without_rcs_B_Nm.x() += stage.roll_torque_nm;
}

void SlvModel::Derivatives(const PlantEval& e, const ContinuousState& s, const PlantInputs& u,
                           StateVector& dx) const {
  const Eigen::Vector3d w = s.w_BI_B();
  // Axisymmetric: J = diag(roll, trans, trans) about the current centre of mass.
  const Eigen::Vector3d j(e.mass.roll_moi_kgm2, e.mass.trans_moi_kgm2, e.mass.trans_moi_kgm2);
  const Eigen::Vector3d h_B = j.cwiseProduct(w);
  dx.segment<3>(ContinuousState::kW) = (e.loads.m_B_Nm - w.cross(h_B)).cwiseQuotient(j);
  const vehicle::StageParams& stage = params.stages[u.vehicle.stage];
  dx[kFuel] = u.vehicle.burning && !stage.HasThrustCurve() ? stage.fuel_flow_kgps : 0.0;
  if (FlowFollowsFraction(stage, s, u.vehicle)) {
    dx[kFuel] = stage.fuel_flow_kgps * std::get<Eval>(e.model).flow_fraction;
  }
  for (int axis = 0; axis < 2; ++axis) {
    const int i = kNozzle + 2 * axis;
    // The nozzle command is the autopilot's command through the TVC gain (gtvc).
    const double cmd_rad = axis == 0 ? params.tvc_gain * u.vehicle.pitch_cmd_rad
                                     : params.tvc_gain * u.vehicle.yaw_cmd_rad;
    const vehicle::ActuatorState d = vehicle::Derivative({s.x[i], s.x[i + 1]}, cmd_rad, params.tvc);
    dx[i] = d.position_rad;
    dx[i + 1] = d.rate_radps;
  }
}

void SlvModel::Project(ContinuousState& s) const {
  for (int i = kNozzle; i < kNozzle + 4; i += 2) {
    const vehicle::ActuatorState a = vehicle::Project({s.x[i], s.x[i + 1]}, params.tvc);
    s.x[i] = a.position_rad;
    s.x[i + 1] = a.rate_radps;
  }
}

RcsMomentLimits SlvModel::StageRcsLimits(int stage) const {
  const vehicle::StageParams& st = params.stages[stage];
  return {st.rcs_roll_moment_max_nm, st.rcs_pitch_yaw_moment_max_nm};
}

void SlvModel::StartStage(ContinuousState& s) const {
  s.x[kFuel] = 0.0;
  s.x.segment<4>(kNozzle).setZero();
}

std::optional<double> SlvModel::BurnoutTime(double t_s, const ContinuousState& s,
                                            const VehicleCommands& c) const {
  if (!c.burning) return std::nullopt;
  const vehicle::StageParams& stage = params.stages[c.stage];
  // A curve ends at its last point (its propellant is the fuel: ThrustCurveTimeScale).
  if (stage.HasThrustCurve()) return std::max(t_s, c.ignition_time_s + stage.BurnTime());
  return t_s + (stage.fuel_mass_kg - FuelExpended(s)) / stage.fuel_flow_kgps;
}

void SlvModel::Burnout(ContinuousState& s, const VehicleCommands& c) const {
  s.x[kFuel] = params.stages[c.stage].fuel_mass_kg;
}

double SlvModel::FuelRemainingKg(const ContinuousState& s, const VehicleCommands& c) const {
  return params.stages[c.stage].fuel_mass_kg - FuelExpended(s);
}

std::optional<vehicle::AirframeDerivatives> SlvModel::ControlDerivatives(
    const PlantEval& e, const PlantInputs& u, const vehicle::AirframeDerivatives* held) const {
  // rocket6 schedules the gains on the slopes at zero incidence (docs/deviations.md 8).
  const double alpha_total_deg = params.original.autopilot_derivatives_at_alpha
                                     ? e.air_data.alpha_total_rad * core::kRadToDeg
                                     : 0.0;
  return vehicle::ComputeAirframeDerivatives(params, params.stages[u.vehicle.stage], e.mass,
                                             e.air_data, std::get<Eval>(e.model).thrust_n,
                                             alpha_total_deg, held);
}

VehicleTelemetry SlvModel::Telemetry(const PlantEval& e, const ContinuousState& s,
                                     const PlantInputs& u) const {
  const Eval& me = std::get<Eval>(e.model);
  VehicleTelemetry t;
  t.stage_number = u.vehicle.stage + 1;
  t.thrust_n = me.thrust_n;
  t.fuel_expended_kg = FuelExpended(s);
  t.eta_rad = EtaRad(s);
  t.zeta_rad = ZetaRad(s);
  t.eta_cmd_rad = params.tvc_gain * u.vehicle.pitch_cmd_rad;
  t.zeta_cmd_rad = params.tvc_gain * u.vehicle.yaw_cmd_rad;
  t.alpha_total_rad = me.aero.alpha_total_rad;
  t.phi_aero_rad = me.aero.phi_aero_rad;
  return t;
}

std::span<const StatePart> SlvModel::StateParts() const {
  static constexpr StatePart kParts[] = {{kFuel, 1, "fuel expended"},
                                         {kNozzle, 4, "nozzle states"}};
  return kParts;
}

}  // namespace rocket6::dynamics
