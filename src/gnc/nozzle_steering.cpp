#include "gnc/nozzle_steering.hpp"

#include <algorithm>
#include <cmath>

namespace rocket6::gnc {
namespace {

// One axis: the deflection whose moment gives the wanted angular acceleration, limited, and
// the integrator advanced while the command is inside the limit. In both axes the moment is
// -T l sin(deflection) (vehicle::NozzleLoads; the yaw moment's cos(eta), at least 0.985 inside
// 10 deg, is left out).
double Axis(const NozzleSteeringParams& p, const NozzleSteeringInputs& in, double error_rad,
            double rate_radps, double aero_moment_nm, double& integral_rad_s) {
  const double wn = p.bandwidth_radps;
  const double accel = wn * wn * (error_rad + integral_rad_s / p.integral_time_s) -
                       2.0 * p.damping * wn * rate_radps;
  const double moment = in.trans_moi_kgm2 * accel - aero_moment_nm;
  const double sin_limit = std::sin(in.limit_rad);
  const double s = -moment / (in.thrust_n * in.arm_m);
  if (std::abs(s) < sin_limit) integral_rad_s += error_rad * in.period_s;
  return std::asin(std::clamp(s, -sin_limit, sin_limit));
}

}  // namespace

NozzleSteeringOutput NozzleSteeringStep(const NozzleSteeringParams& p,
                                        const NozzleSteeringInputs& in, NozzleSteeringState& s) {
  NozzleSteeringOutput out;
  if (!(in.thrust_n > 0.0) || !(in.arm_m > 0.0)) return out;
  const Eigen::Vector3d rate_error = in.w_BI_B_radps - in.w_cmd_B_radps;
  out.eta_cmd_rad =
      Axis(p, in, in.error_B_rad.y(), rate_error.y(), in.m_aero_B_Nm.y(), s.integral_pitch_rad_s);
  out.zeta_cmd_rad =
      Axis(p, in, in.error_B_rad.z(), rate_error.z(), in.m_aero_B_Nm.z(), s.integral_yaw_rad_s);
  return out;
}

}  // namespace rocket6::gnc
