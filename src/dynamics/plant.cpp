#include "dynamics/plant.hpp"

#include <cmath>
#include <variant>

#include "env/gravity.hpp"

namespace rocket6::dynamics {

env::AirState Atmosphere(const PlantParams& p, double alt_m) {
  switch (p.atmosphere) {
    case AtmosphereModel::kUs76:
      if (p.us76_vacuum_above_84852_m) return env::Us76OriginalTop(alt_m);
      return p.us76_isothermal_top ? env::Us76IsothermalTop(alt_m) : env::Us76(alt_m);
    case AtmosphereModel::kTable:
      return env::WeatherAtmosphere(p.table_atmosphere, alt_m);
    case AtmosphereModel::kNone:
      break;
  }
  return env::AirState{0.0, 0.0, 0.0, 0.0};
}

namespace {

// The part of an evaluation the gust reaches: the air data of the velocity wrt the air, the
// vehicle's loads on them, the RCS moment and the specific force.
void VehicleLoads(const ContinuousState& s, const PlantParams& p, const PlantInputs& u, bool full,
                  PlantEval& e) {
  const Eigen::Vector3d v_BA_B = e.v_BA_B_mean - u.v_gust_B_mps;
  std::visit(
      [&](const auto& model) {
        e.air_data =
            vehicle::ComputeAirData(v_BA_B, e.air.density_kgpm3, e.air.speed_of_sound_mps,
                                    full || model.kAirDataAnglesInDerivatives, u.airspeed_lag_mps);
        model.Loads(s, u, e);
      },
      p.vehicle);
  SetRcsMoment(e, u.m_rcs_B_Nm);
  e.f_sp_B = e.loads.f_B_N / e.mass.mass_kg;
}

}  // namespace

PlantEval Evaluate(double t_s, const ContinuousState& s, const PlantParams& p, const PlantInputs& u,
                   EvalPurpose purpose) {
  const bool full = purpose == EvalPurpose::kFull;
  PlantEval e;
  e.t_s = t_s;
  const Eigen::Vector3d r_BI_I = s.r_BI_I();
  const Eigen::Vector3d v_BI_I = s.v_BI_I();
  e.T_BI = s.T_BI();
  // The Earth turns about the polar axis, which leaves a point's distance from that axis and
  // its height above the equator as they are: latitude and altitude follow from the inertial
  // position itself, and the local level frame built on the inertial longitude is T_DI
  // (= T_DE T_EI) without the Earth-fixed position or a matrix product. Only the Earth-fixed
  // longitude needs the rotation.
  const frames::LocalLevel ll = frames::EcefToLocalLevel(
      r_BI_I, p.earth, full ? frames::GeodeticAngles::kLatitude : frames::GeodeticAngles::kNone);
  e.geodetic = ll.geodetic;
  e.T_DI = ll.T_DE;
  if (full) {
    const Eigen::Vector3d r_BI_E = frames::T_EI(t_s, p.earth) * r_BI_I;
    e.geodetic.lon_rad = std::atan2(r_BI_E.y(), r_BI_E.x());
  }

  // Velocity wrt Earth: v_BE = v_BI - w_EI x r (Coriolis theorem), then into NED.
  const Eigen::Vector3d w_EI_I = p.earth.w_EI_I();
  const Eigen::Vector3d v_BE_I = v_BI_I - w_EI_I.cross(r_BI_I);
  e.v_BE_D = e.T_DI * v_BE_I;
  e.w_BE_B = s.w_BI_B() - e.T_BI * w_EI_I;

  e.air = Atmosphere(p, e.geodetic.alt_m);
  e.v_WE_D_raw = env::WindNed(p.wind, e.geodetic.alt_m);
  e.v_WE_D = p.wind.smoothing_time_s > 0.0 ? Eigen::Vector3d(s.v_WE_D()) : e.v_WE_D_raw;
  e.v_BA_B_mean = e.T_BI * (v_BE_I - e.T_DI.transpose() * e.v_WE_D);
  e.g_I = p.gravity_j2_north_reversed ? env::GravitationOriginalNorthSign(r_BI_I, p.earth)
                                      : env::Gravitation(r_BI_I, p.earth);
  VehicleLoads(s, p, u, full, e);
  return e;
}

void EvaluateUnderNewGust(PlantEval& e, const ContinuousState& s, const PlantParams& p,
                          const PlantInputs& u, EvalPurpose purpose) {
  VehicleLoads(s, p, u, purpose == EvalPurpose::kFull, e);
}

void SetRcsMoment(PlantEval& e, const Eigen::Vector3d& m_rcs_B_Nm) {
  e.loads.m_B_Nm = e.m_without_rcs_B_Nm + m_rcs_B_Nm;
}

StateVector Derivatives(double t_s, const ContinuousState& s, const PlantParams& p,
                        const PlantInputs& u) {
  return DerivativesFrom(Evaluate(t_s, s, p, u, EvalPurpose::kDerivatives), s, p, u);
}

StateVector InputDerivativesFrom(const PlantEval& e, const ContinuousState& s, const PlantParams& p,
                                 const PlantInputs& u) {
  StateVector dx = StateVector::Zero();
  std::visit([&](const auto& model) { model.Derivatives(e, s, u, dx); }, p.vehicle);
  return dx;
}

StateVector DerivativesFrom(const PlantEval& e, const ContinuousState& s, const PlantParams& p,
                            const PlantInputs& u) {
  StateVector dx = StateVector::Zero();
  dx.segment<3>(ContinuousState::kR) = s.v_BI_I();
  const Eigen::Vector3d f_sp_I = e.T_BI.transpose() * e.f_sp_B;
  dx.segment<3>(ContinuousState::kV) = f_sp_I + e.g_I;
  dx.segment<3>(ContinuousState::kDv) = f_sp_I;

  // Euler's equations with the model's inertia, and the model's own states.
  std::visit([&](const auto& model) { model.Derivatives(e, s, u, dx); }, p.vehicle);
  if (p.wind.smoothing_time_s > 0.0) {
    dx.segment<3>(ContinuousState::kWind) =
        env::SmoothedWindDerivative(e.v_WE_D_raw, s.v_WE_D(), p.wind.smoothing_time_s);
  }

  // q' = 1/2 q (x) (0, w): scalar part -1/2 v.w, vector part 1/2 (q_w w + v x w).
  const Eigen::Vector3d w = s.w_BI_B();
  const double qw = s.x[ContinuousState::kQ];
  const Eigen::Vector3d qv = s.x.segment<3>(ContinuousState::kQ + 1);
  dx[ContinuousState::kQ] = -0.5 * qv.dot(w);
  dx.segment<3>(ContinuousState::kQ + 1) = 0.5 * (qw * w + qv.cross(w));
  return dx;
}

namespace {

// After a step: the quaternion back to unit norm, the model's states projected (SLV: the
// nozzle states onto their limits).
void FinishStep(const PlantParams& p, ContinuousState& s) {
  s.x.segment<4>(ContinuousState::kQ).normalize();
  std::visit([&](const auto& model) { model.Project(s); }, p.vehicle);
}

StateVector FirstStage(double t_s, const PlantParams& p, const PlantInputs& u,
                       const ContinuousState& s, const PlantEval* at_start) {
  return at_start != nullptr ? DerivativesFrom(*at_start, s, p, u) : Derivatives(t_s, s, p, u);
}

}  // namespace

void Rk4Step(double t_s, double h_s, const PlantParams& p, const PlantInputs& u, ContinuousState& s,
             const PlantEval* at_start) {
  ContinuousState k;
  const StateVector k1 = FirstStage(t_s, p, u, s, at_start);
  k.x = s.x + 0.5 * h_s * k1;
  const StateVector k2 = Derivatives(t_s + 0.5 * h_s, k, p, u);
  k.x = s.x + 0.5 * h_s * k2;
  const StateVector k3 = Derivatives(t_s + 0.5 * h_s, k, p, u);
  k.x = s.x + h_s * k3;
  const StateVector k4 = Derivatives(t_s + h_s, k, p, u);
  s.x += (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  FinishStep(p, s);
}

namespace {

// Heun's step from its first slope k1 = f(t_s, s), before FinishStep.
void HeunFrom(const StateVector& k1, double t_s, double h_s, const PlantParams& p,
              const PlantInputs& u, ContinuousState& s) {
  ContinuousState k;
  k.x = s.x + h_s * k1;
  const StateVector k2 = Derivatives(t_s + h_s, k, p, u);
  s.x += (0.5 * h_s) * (k1 + k2);
}

}  // namespace

void HeunStep(double t_s, double h_s, const PlantParams& p, const PlantInputs& u,
              ContinuousState& s, const PlantEval* at_start) {
  HeunFrom(FirstStage(t_s, p, u, s, at_start), t_s, h_s, p, u, s);
  FinishStep(p, s);
}

void Ab2Step(double t_s, double h_s, const PlantParams& p, const PlantInputs& u, ContinuousState& s,
             StepHistory& history, const PlantEval* at_start) {
  const StateVector f = FirstStage(t_s, p, u, s, at_start);
  if (history.valid && h_s <= 2.0 * history.h_prev_s) {
    if (history.f_under_last_inputs) {
      // The slopes' difference where the inputs reach (InputDerivativesFrom), +0 elsewhere:
      // what f - DerivativesFrom(under the last inputs) is, bit for bit, without the rest of
      // that evaluation.
      constexpr int kW = ContinuousState::kW, kM = ContinuousState::kModel;
      constexpr int kMn = ContinuousState::kModelSize;
      const StateVector& g = *history.f_under_last_inputs;
      StateVector diff = StateVector::Zero();
      diff.segment<3>(kW) = f.segment<3>(kW) - g.segment<3>(kW);
      diff.segment<kMn>(kM) = f.segment<kMn>(kM) - g.segment<kMn>(kM);
      history.dx_prev += diff;
    }
    const double half_r = 0.5 * h_s / history.h_prev_s;
    s.x += h_s * ((1.0 + half_r) * f - half_r * history.dx_prev);
  } else {
    HeunFrom(f, t_s, h_s, p, u, s);
  }
  FinishStep(p, s);
  history.dx_prev = f;
  history.h_prev_s = h_s;
  history.valid = true;
  history.f_under_last_inputs.reset();
}

void IntegrationStep(Integrator method, double t_s, double h_s, const PlantParams& p,
                     const PlantInputs& u, ContinuousState& s, const PlantEval* at_start,
                     StepHistory* history) {
  switch (method) {
    case Integrator::kRk4:
      Rk4Step(t_s, h_s, p, u, s, at_start);
      return;
    case Integrator::kHeun:
      HeunStep(t_s, h_s, p, u, s, at_start);
      return;
    case Integrator::kAb2:
      if (history != nullptr) {
        Ab2Step(t_s, h_s, p, u, s, *history, at_start);
      } else {
        HeunStep(t_s, h_s, p, u, s, at_start);
      }
      return;
  }
}

std::optional<vehicle::AirframeDerivatives> ControlDerivatives(
    const PlantParams& p, const PlantEval& e, const PlantInputs& u,
    const vehicle::AirframeDerivatives* held) {
  return std::visit([&](const auto& model) { return model.ControlDerivatives(e, u, held); },
                    p.vehicle);
}

VehicleTelemetry Telemetry(const PlantParams& p, const PlantEval& e, const ContinuousState& s,
                           const PlantInputs& u) {
  return std::visit([&](const auto& model) { return model.Telemetry(e, s, u); }, p.vehicle);
}

std::optional<NozzleGeometry> NozzleOf(const VehicleModel& m, const PlantEval& e, int stage) {
  const auto* slv = std::get_if<SlvModel>(&m);
  if (slv == nullptr) return std::nullopt;
  const vehicle::SlvParams& p = slv->params;
  NozzleGeometry g;
  g.thrust_n = std::get<SlvModel::Eval>(e.model).thrust_n;
  g.arm_m =
      p.stages[static_cast<std::size_t>(stage)].NozzleStation(p.nozzle_station_m) - e.mass.xcg_m;
  g.limit_rad = p.tvc.position_limit_rad;
  g.gain = p.tvc_gain;
  return g;
}

}  // namespace rocket6::dynamics
