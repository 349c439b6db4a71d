#include "dynamics/daveml_model.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/plant.hpp"

namespace rocket6::dynamics {
namespace {

// One file's variables during an evaluation: on the stack, so that the step allocates nothing.
struct Values {
  std::array<double, kDaveMlMaxVariables> x;
  std::span<double> Of(const DaveMlPart& part) {
    std::copy(part.initial.begin(), part.initial.end(), x.begin());
    return {x.data(), part.initial.size()};
  }
};

void Set(std::span<double> v, const DaveMlSignal& s, double si_value) {
  if (s.present()) v[s.variable] = si_value / s.si_factor;
}

double Get(std::span<const double> v, const DaveMlSignal& s, double absent = 0.0) {
  return s.present() ? v[s.variable] * s.si_factor : absent;
}

// The flight condition into whichever of these inputs a file declares.
void SetFlight(const DaveMlPart& part, const PlantEval& e, const ContinuousState& s,
               std::span<double> v) {
  const auto& a = e.air_data;
  const double values[kDaveMlFlightInputs] = {a.alpha_rad,
                                              a.beta_rad,
                                              a.airspeed_mps,
                                              a.mach,
                                              a.qbar_pa,
                                              e.geodetic.alt_m,
                                              s.x[ContinuousState::kW],
                                              s.x[ContinuousState::kW + 1],
                                              s.x[ContinuousState::kW + 2]};
  for (int i = 0; i < kDaveMlFlightInputs; ++i) Set(v, part.flight[i], values[i]);
}

}  // namespace

const char* DaveMlFlightInputName(int input) {
  static constexpr const char* kNames[kDaveMlFlightInputs] = {
      "angleOfAttack",      "angleOfSideslip", "trueAirspeed",         "mach",
      "dynamicPressure",    "altitudeMSL",     "bodyAngularRate_Roll", "bodyAngularRate_Pitch",
      "bodyAngularRate_Yaw"};
  return kNames[input];
}

void DaveMlRocketModel::SetInertiaInputs(int stage, double fuel_used_kg,
                                         std::span<double> values) const {
  Set(values, params.stages_dropped, stage);
  for (int k = 0; k < StageCount(); ++k) {
    const DaveMlRocketParams::Stage& st = params.stages[k];
    const double used = k < stage ? st.fuel_capacity_kg : k == stage ? fuel_used_kg : 0.0;
    Set(values, st.fuel_used, used);
  }
}

Eigen::Matrix3d DaveMlRocketModel::InertiaTensor(std::span<const double> v) const {
  const DaveMlRocketParams& p = params;
  const double ixy = Get(v, p.product_of_inertia[0]);
  const double iyz = Get(v, p.product_of_inertia[1]);
  const double izx = Get(v, p.product_of_inertia[2]);
  // Products of inertia are the positive integrals (Ixy = int x y dm); the tensor carries them
  // with a minus sign.
  Eigen::Matrix3d j;
  j << Get(v, p.moment_of_inertia[0]), -ixy, -izx,  //
      -ixy, Get(v, p.moment_of_inertia[1]), -iyz,   //
      -izx, -iyz, Get(v, p.moment_of_inertia[2]);
  return j;
}

Eigen::Matrix3d DaveMlRocketModel::InertiaRate(int stage, double fuel_used_kg) const {
  const DaveMlRocketParams::Stage& st = params.stages[stage];
  // A thousandth of the load either side: exact for the linear interpolation of NASA's file,
  // and far above rounding for any smooth one.
  const double h = 1e-3 * st.fuel_capacity_kg;
  const double lo = std::max(0.0, fuel_used_kg - h);
  const double hi = std::min(st.fuel_capacity_kg, fuel_used_kg + h);
  Values buffer;
  const auto tensor_at = [&](double fuel_kg) {
    const std::span<double> v = buffer.Of(params.inertia);
    SetInertiaInputs(stage, fuel_kg, v);
    params.inertia.model->Evaluate(v);
    return InertiaTensor(v);
  };
  return (tensor_at(hi) - tensor_at(lo)) * (st.fuel_flow_kgps / (hi - lo));
}

void DaveMlRocketModel::Loads(const ContinuousState& s, const PlantInputs& u, PlantEval& e) const {
  const DaveMlRocketParams& p = params;
  Eval& me = e.model.emplace<Eval>();
  Values buffer;

  // Mass properties from the fuel burned and the stages dropped.
  {
    const std::span<double> v = buffer.Of(p.inertia);
    SetInertiaInputs(u.vehicle.stage, s.x[kFuel], v);
    SetFlight(p.inertia, e, s, v);
    p.inertia.model->Evaluate(v);
    e.mass.mass_kg = Get(v, p.mass);
    me.J_B_kgm2 = InertiaTensor(v);
    for (int i = 0; i < 3; ++i) me.r_cm_mrc_B_m[i] = Get(v, p.cm_wrt_mrc[i]);
    e.mass.roll_moi_kgm2 = me.J_B_kgm2(0, 0);
    e.mass.trans_moi_kgm2 = me.J_B_kgm2(1, 1);
  }

  // Thrust and mass flow from the firing flags.
  Eigen::Vector3d f_thrust_B, m_thrust_B;
  {
    const std::span<double> v = buffer.Of(p.propulsion);
    for (int k = 0; k < StageCount(); ++k) {
      Set(v, p.stages[k].firing, u.vehicle.burning && k == u.vehicle.stage ? 1.0 : 0.0);
    }
    SetFlight(p.propulsion, e, s, v);
    p.propulsion.model->Evaluate(v);
    for (int i = 0; i < 3; ++i) {
      f_thrust_B[i] = Get(v, p.thrust_force[i]);
      m_thrust_B[i] = Get(v, p.thrust_moment[i]);
    }
    me.thrust_n = f_thrust_B.x();
    me.mass_flow_kgps = u.vehicle.burning ? p.stages[u.vehicle.stage].fuel_flow_kgps : 0.0;
  }

  // Aerodynamic coefficients about the moment reference centre, into loads at the centre of
  // mass.
  e.aero_loads = {};
  const auto& air = e.air_data;
  if (air.airspeed_mps > 0.0) {
    const std::span<double> v = buffer.Of(p.aero);
    SetFlight(p.aero, e, s, v);
    p.aero.model->Evaluate(v);
    const double area_m2 =
        p.ref_area_override_m2 > 0.0 ? p.ref_area_override_m2 : Get(v, p.ref_area);
    const double qs = air.qbar_pa * area_m2;
    Eigen::Vector3d c(Get(v, p.force_coef[0]), Get(v, p.force_coef[1]), Get(v, p.force_coef[2]));
    Eigen::Vector3d f_B;
    if (p.body_force_coefficients) {
      f_B = qs * c;
    } else {
      // Drag against the air-relative velocity, lift normal to it in the body x-z plane, side
      // force along body y (as vehicle::ConstantAeroLoads).
      const double ca = std::cos(air.alpha_rad), sa = std::sin(air.alpha_rad);
      const Eigen::Vector3d x_W_B = air.v_BA_B / air.airspeed_mps;
      const Eigen::Vector3d z_W_B(-sa, 0.0, ca);
      f_B = qs * (-c[2] * x_W_B - c[0] * z_W_B + Eigen::Vector3d(0.0, c[1], 0.0));
    }
    const double b = Get(v, p.ref_length_lat), cbar = Get(v, p.ref_length_long);
    const Eigen::Vector3d m_mrc_B(qs * b * Get(v, p.moment_coef[0]),
                                  qs * cbar * Get(v, p.moment_coef[1]),
                                  qs * b * Get(v, p.moment_coef[2]));
    e.aero_loads.f_B_N = f_B;
    e.aero_loads.m_B_Nm = m_mrc_B - me.r_cm_mrc_B_m.cross(f_B);
  }
  e.loads.f_B_N = e.aero_loads.f_B_N + f_thrust_B;
  e.m_without_rcs_B_Nm = e.aero_loads.m_B_Nm + m_thrust_B;
  if (p.inertia_rate_moment_factor != 0.0 && u.vehicle.burning) {
    e.m_without_rcs_B_Nm -=
        p.inertia_rate_moment_factor * (InertiaRate(u.vehicle.stage, s.x[kFuel]) * e.w_BE_B);
  }
}

void DaveMlRocketModel::Derivatives(const PlantEval& e, const ContinuousState& s,
                                    const PlantInputs&, StateVector& dx) const {
  const Eval& me = std::get<Eval>(e.model);
  const Eigen::Vector3d w = s.w_BI_B();
  const Eigen::Vector3d h_B = me.J_B_kgm2 * w;
  dx.segment<3>(ContinuousState::kW) = me.J_B_kgm2.inverse() * (e.loads.m_B_Nm - w.cross(h_B));
  dx[kFuel] = me.mass_flow_kgps;
}

std::optional<double> DaveMlRocketModel::BurnoutTime(double t_s, const ContinuousState& s,
                                                     const VehicleCommands& c) const {
  if (!c.burning) return std::nullopt;
  const DaveMlRocketParams::Stage& st = params.stages[c.stage];
  return t_s + (st.fuel_capacity_kg - s.x[kFuel]) / st.fuel_flow_kgps;
}

VehicleTelemetry DaveMlRocketModel::Telemetry(const PlantEval& e, const ContinuousState& s,
                                              const PlantInputs& u) const {
  VehicleTelemetry t;
  t.stage_number = u.vehicle.stage + 1;
  t.thrust_n = std::get<Eval>(e.model).thrust_n;
  t.fuel_expended_kg = s.x[kFuel];
  t.alpha_total_rad = e.air_data.alpha_total_rad;
  t.phi_aero_rad = e.air_data.phi_aero_rad;
  return t;
}

std::span<const StatePart> DaveMlRocketModel::StateParts() const {
  static constexpr StatePart kParts[] = {{kFuel, 1, "fuel burned by the active stage"}};
  return kParts;
}

}  // namespace rocket6::dynamics
