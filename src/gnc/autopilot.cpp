#include "gnc/autopilot.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace rocket6::gnc {

using core::kDegToRad;
using core::kRadToDeg;

AirframeDerivatives ComputeAirframeDerivatives(const vehicle::SlvParams& slv,
                                               const vehicle::StageParams& stage,
                                               const vehicle::MassProperties& mass,
                                               const vehicle::AirData& air, double thrust_n,
                                               double alpha_total_deg) {
  AirframeDerivatives d;
  const auto& t = stage.aero;
  const double mach = air.mach;
  const double speed = air.airspeed_mps;
  const double alpha_limit_deg = slv.alpha_limit_rad * kRadToDeg;
  const double alpha_deg = std::min(alpha_total_deg, alpha_limit_deg - 3.0);
  const double hi = alpha_deg + 3.0;
  const double lo = std::max(alpha_deg - 3.0, 0.0);
  const double arm_ref = (stage.xcg_ref_m - mass.xcg_m) / slv.ref_length_m;
  // Where the tables share their axes (vehicle::FindSharedAxes), Mach and each alpha are
  // located once for all of them; the same values as a search per table.
  const auto cn0 = [&](double alpha) { return t.cn0.Eval(mach, alpha); };
  const auto clm0 = [&](double alpha) { return t.clm0.Eval(mach, alpha); };
  double cn_hi, cn_lo, cm_hi, cm_lo, cn_limit, clmq;
  if (t.shared_axes) {
    const core::AxisCell m = core::LocateOnAxis(t.cn0.x1(), mach);
    const core::AxisCell a_hi = core::LocateOnAxis(t.cn0.x2(), hi);
    const core::AxisCell a_lo = core::LocateOnAxis(t.cn0.x2(), lo);
    const core::AxisCell a_limit = core::LocateOnAxis(t.cn0.x2(), alpha_limit_deg);
    cn_hi = t.cn0.EvalAt(m, a_hi), cn_lo = t.cn0.EvalAt(m, a_lo);
    cm_hi = t.clm0.EvalAt(m, a_hi), cm_lo = t.clm0.EvalAt(m, a_lo);
    cn_limit = t.cn0.EvalAt(m, a_limit);
    clmq = t.clmq_per_rad.EvalAt(m);
  } else {
    cn_hi = cn0(hi), cn_lo = cn0(lo), cm_hi = clm0(hi), cm_lo = clm0(lo);
    cn_limit = cn0(alpha_limit_deg);
    clmq = t.clmq_per_rad.Eval(mach);
  }
  d.cla_per_deg = (cn_hi - cn_lo) / (hi - lo);
  d.cma_per_deg = (cm_hi - cm_lo) / (hi - lo) - d.cla_per_deg * arm_ref;
  d.static_margin_cal = d.cla_per_deg != 0.0 ? -d.cma_per_deg / d.cla_per_deg : 0.0;

  const double qs = air.qbar_pa * slv.ref_area_m2;
  const double qsd = qs * slv.ref_length_m;
  const double iyy = mass.trans_moi_kgm2;
  d.dla = qs / mass.mass_kg * d.cla_per_deg * kRadToDeg;
  d.dma = qsd / iyy * d.cma_per_deg * kRadToDeg;
  d.dmq = speed > 0 ? qsd / iyy * slv.ref_length_m / (2 * speed) * clmq : 0.0;
  const double arm = slv.nozzle_station_m - mass.xcg_m;
  d.dmde = -arm * slv.tvc_gain * thrust_n / iyy;
  // Axisymmetric body: the yaw plane mirrors the pitch plane (cyb = -cla, cnb = -cma).
  d.dyb = -d.dla;
  d.dnb = -d.dma;
  d.dnr = d.dmq;
  d.dndr = d.dmde;

  const double g = core::kG0;
  const double aero_limit = cn_limit * qs / mass.mass_kg;
  d.load_limit_mps2 = std::min(aero_limit, slv.load_limit_g * g);
  return d;
}

AccelAutopilotOutput AccelAutopilotStep(const AccelAutopilotParams& p, const AirframeDerivatives& d,
                                        double qbar_pa, double speed_mps,
                                        const Eigen::Vector3d& f_sp_B, const Eigen::Vector3d& w_B,
                                        double an_cmd_mps2, double al_cmd_mps2, double h_s,
                                        AccelAutopilotState& s) {
  AccelAutopilotOutput out;
  if (d.dla == 0.0 || d.dmde == 0.0 || speed_mps <= 0.0) return out;
  const double lim = d.load_limit_mps2;
  const double an = std::clamp(an_cmd_mps2, -lim, lim);
  const double al = std::clamp(al_cmd_mps2, -lim, lim);
  const double v = speed_mps;

  // Closed-loop poles scheduled with dynamic pressure (the original's schedule, MODELS.md
  // 10.13): complex pair wc, zeta and real pole pc.
  const auto schedule = [&](double factor, double& wc, double& pc) {
    wc = (0.1 + 0.5e-5 * (qbar_pa - 20000.0)) * (1.0 + factor);
    pc = 0.7 + 1e-5 * (qbar_pa - 20000.0) * (1.0 + factor);
  };

  // Pitch loop: feedback of normal specific force f_z, pitch rate and the integral of the
  // acceleration error.
  double wc = 0.0, pc = 0.0;
  schedule(p.freq_factor_pitch, wc, pc);
  double z = p.zeta_pitch;
  out.k3 = wc * wc * pc / (d.dla * d.dmde);
  out.k2 = (2 * z * wc + pc + d.dmq - d.dla / v) / d.dmde;
  out.k1 = (wc * wc + 2 * z * wc * pc + d.dma + d.dmq * d.dla / v - out.k2 * d.dmde * d.dla / v) /
               (d.dla * d.dmde) -
           p.gain_pitch;
  const double zdot_p = an + f_sp_B.z();
  s.z_pitch += zdot_p * h_s;
  out.delta_pitch_rad =
      out.k1 * f_sp_B.z() - out.k2 * w_B.y() + out.k3 * s.z_pitch + p.gain_pitch * zdot_p;

  // Yaw loop, the mirror image. The original used dnb/V in k1 where the pitch law has dla/V
  // (MODELS.md 12 item 11); here the yaw law mirrors the pitch law with dyb/V.
  schedule(p.freq_factor_yaw, wc, pc);
  z = p.zeta_yaw;
  const double k3y = -wc * wc * pc / (d.dyb * d.dndr);
  const double k2y = (2 * z * wc + pc + d.dnr + d.dyb / v) / d.dndr;
  const double k1y =
      (-wc * wc - 2 * z * wc * pc + d.dnb + d.dnr * d.dyb / v - k2y * d.dndr * d.dyb / v) /
          (d.dyb * d.dndr) -
      p.gain_yaw;
  const double zdot_y = al - f_sp_B.y();
  s.z_yaw += zdot_y * h_s;
  out.delta_yaw_rad = -k1y * f_sp_B.y() - k2y * w_B.z() + k3y * s.z_yaw + p.gain_yaw * zdot_y;

  out.delta_pitch_rad = std::clamp(out.delta_pitch_rad, -p.delta_limit_rad, p.delta_limit_rad);
  out.delta_yaw_rad = std::clamp(out.delta_yaw_rad, -p.delta_limit_rad, p.delta_limit_rad);
  return out;
}

}  // namespace rocket6::gnc
