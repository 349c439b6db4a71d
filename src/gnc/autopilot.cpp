#include "gnc/autopilot.hpp"

#include <algorithm>
#include <cmath>

namespace rocket6::gnc {

AccelAutopilotOutput AccelAutopilotStep(const AccelAutopilotParams& p,
                                        const vehicle::AirframeDerivatives& d, double qbar_pa,
                                        double speed_mps, const Eigen::Vector3d& f_sp_B,
                                        const Eigen::Vector3d& w_B, double an_cmd_mps2,
                                        double al_cmd_mps2, double h_s, AccelAutopilotState& s) {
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
  const double k1_term = p.yaw_gain_dnb ? d.dnb : d.dyb;
  const double k1y =
      (-wc * wc - 2 * z * wc * pc + d.dnb + d.dnr * d.dyb / v - k2y * d.dndr * k1_term / v) /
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
