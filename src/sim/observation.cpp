#include "sim/observation.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "frames/rotations.hpp"

namespace rocket6::sim {

using core::kRadToDeg;

const std::array<Column, 83> kTrajectoryColumns = {{
    {"time_s", &Observation::time_s},
    {"alt_m", &Observation::alt_m},
    {"lat_deg", &Observation::lat_deg},
    {"lon_deg", &Observation::lon_deg},
    {"vn_mps", &Observation::vn_mps},
    {"ve_mps", &Observation::ve_mps},
    {"vd_mps", &Observation::vd_mps},
    {"psi_deg", &Observation::psi_deg},
    {"theta_deg", &Observation::theta_deg},
    {"phi_deg", &Observation::phi_deg},
    {"p_degps", &Observation::p_degps},
    {"q_degps", &Observation::q_degps},
    {"r_degps", &Observation::r_degps},
    {"rho_kgpm3", &Observation::rho_kgpm3},
    {"mach", &Observation::mach},
    {"qbar_pa", &Observation::qbar_pa},
    {"pressure_pa", &Observation::pressure_pa},
    {"temperature_k", &Observation::temperature_k},
    {"sound_speed_mps", &Observation::sound_speed_mps},
    {"alpha_deg", &Observation::alpha_deg},
    {"beta_deg", &Observation::beta_deg},
    {"airspeed_mps", &Observation::airspeed_mps},
    {"dvbe_mps", &Observation::dvbe_mps},
    {"dvbi_mps", &Observation::dvbi_mps},
    {"dbi_m", &Observation::dbi_m},
    {"gravity_mps2", &Observation::gravity_mps2},
    {"x_I_m", &Observation::x_I_m},
    {"y_I_m", &Observation::y_I_m},
    {"z_I_m", &Observation::z_I_m},
    {"fpa_deg", &Observation::fpa_deg},
    {"fpa_inertial_deg", &Observation::fpa_inertial_deg},
    {"heading_deg", &Observation::heading_deg},
    {"mass_kg", &Observation::mass_kg},
    {"thrust_n", &Observation::thrust_n},
    {"stage", &Observation::stage},
    {"fuel_expended_kg", &Observation::fuel_expended_kg},
    {"eta_deg", &Observation::eta_deg},
    {"zeta_deg", &Observation::zeta_deg},
    {"eta_cmd_deg", &Observation::eta_cmd_deg},
    {"zeta_cmd_deg", &Observation::zeta_cmd_deg},
    {"rcs_roll", &Observation::rcs_roll},
    {"rcs_pitch", &Observation::rcs_pitch},
    {"rcs_yaw", &Observation::rcs_yaw},
    {"load_factor_g", &Observation::load_factor_g},
    {"lateral_g", &Observation::lateral_g},
    {"axial_g", &Observation::axial_g},
    {"alpha_total_deg", &Observation::alpha_total_deg},
    {"phi_aero_deg", &Observation::phi_aero_deg},
    {"wind_n_mps", &Observation::wind_n_mps},
    {"wind_e_mps", &Observation::wind_e_mps},
    {"wind_d_mps", &Observation::wind_d_mps},
    {"gust_mps", &Observation::gust_mps},
    {"nav_pos_err_m", &Observation::nav_pos_err_m},
    {"nav_vel_err_mps", &Observation::nav_vel_err_mps},
    {"nav_tilt_err_mrad", &Observation::nav_tilt_err_mrad},
    {"nav_dx_m", &Observation::nav_dx_m},
    {"nav_dy_m", &Observation::nav_dy_m},
    {"nav_dz_m", &Observation::nav_dz_m},
    {"nav_dvx_mps", &Observation::nav_dvx_mps},
    {"nav_dvy_mps", &Observation::nav_dvy_mps},
    {"nav_dvz_mps", &Observation::nav_dvz_mps},
    {"nav_tilt_x_mrad", &Observation::nav_tilt_x_mrad},
    {"nav_tilt_y_mrad", &Observation::nav_tilt_y_mrad},
    {"nav_tilt_z_mrad", &Observation::nav_tilt_z_mrad},
    {"gps_updates", &Observation::gps_updates},
    {"gps_gdop", &Observation::gps_gdop},
    {"gps_sig_x_m", &Observation::gps_sig_x_m},
    {"gps_sig_y_m", &Observation::gps_sig_y_m},
    {"gps_sig_z_m", &Observation::gps_sig_z_m},
    {"gps_sig_vx_mps", &Observation::gps_sig_vx_mps},
    {"gps_sig_vy_mps", &Observation::gps_sig_vy_mps},
    {"gps_sig_vz_mps", &Observation::gps_sig_vz_mps},
    {"gps_sig_clock_m", &Observation::gps_sig_clock_m},
    {"gps_sig_drift_mps", &Observation::gps_sig_drift_mps},
    {"gps_res_pr1_m", &Observation::gps_res_pr1_m},
    {"gps_res_pr2_m", &Observation::gps_res_pr2_m},
    {"gps_res_pr3_m", &Observation::gps_res_pr3_m},
    {"gps_res_pr4_m", &Observation::gps_res_pr4_m},
    {"gps_res_rr1_mps", &Observation::gps_res_rr1_mps},
    {"gps_res_rr2_mps", &Observation::gps_res_rr2_mps},
    {"gps_res_rr3_mps", &Observation::gps_res_rr3_mps},
    {"gps_res_rr4_mps", &Observation::gps_res_rr4_mps},
    {"star_fixes", &Observation::star_fixes},
}};

Observation Observe(double t_s, const dynamics::ContinuousState& s, const dynamics::PlantParams& p,
                    const dynamics::PlantInputs& u, const std::array<int, 3>& rcs) {
  const dynamics::PlantEval e = dynamics::Evaluate(t_s, s, p, u);
  const Eigen::Matrix3d T_BD = e.T_BI * e.T_DI.transpose();
  const frames::Euler321 eu = frames::Euler321FromDcm(T_BD);
  Observation o{};
  o.time_s = t_s;
  o.alt_m = e.geodetic.alt_m;
  o.lat_deg = e.geodetic.lat_rad * kRadToDeg;
  o.lon_deg = e.geodetic.lon_rad * kRadToDeg;
  o.vn_mps = e.v_BE_D.x();
  o.ve_mps = e.v_BE_D.y();
  o.vd_mps = e.v_BE_D.z();
  o.psi_deg = eu.psi_rad * kRadToDeg;
  o.theta_deg = eu.theta_rad * kRadToDeg;
  o.phi_deg = eu.phi_rad * kRadToDeg;
  o.p_degps = s.w_BI_B().x() * kRadToDeg;
  o.q_degps = s.w_BI_B().y() * kRadToDeg;
  o.r_degps = s.w_BI_B().z() * kRadToDeg;
  o.rho_kgpm3 = e.air.density_kgpm3;
  o.pressure_pa = e.air.pressure_pa;
  o.temperature_k = e.air.temperature_k;
  o.sound_speed_mps = e.air.speed_of_sound_mps;
  o.mach = e.air_data.mach;
  o.qbar_pa = e.air_data.qbar_pa;
  o.alpha_deg = e.air_data.alpha_rad * kRadToDeg;
  o.beta_deg = e.air_data.beta_rad * kRadToDeg;
  o.airspeed_mps = e.air_data.airspeed_mps;
  o.dvbe_mps = e.v_BE_D.norm();
  o.dvbi_mps = s.v_BI_I().norm();
  o.dbi_m = s.r_BI_I().norm();
  o.gravity_mps2 = e.g_I.norm();
  o.x_I_m = s.r_BI_I().x();
  o.y_I_m = s.r_BI_I().y();
  o.z_I_m = s.r_BI_I().z();
  const Eigen::Vector3d& v = e.v_BE_D;
  o.fpa_deg = std::atan2(-v.z(), std::hypot(v.x(), v.y())) * kRadToDeg;
  o.heading_deg = std::atan2(v.y(), v.x()) * kRadToDeg;
  const Eigen::Vector3d r = s.r_BI_I(), vi = s.v_BI_I();
  o.fpa_inertial_deg =
      std::asin(std::clamp(r.dot(vi) / (r.norm() * vi.norm()), -1.0, 1.0)) * kRadToDeg;
  const dynamics::VehicleTelemetry vt = dynamics::Telemetry(p, e, s, u);
  o.mass_kg = e.mass.mass_kg;
  o.thrust_n = vt.thrust_n;
  o.stage = vt.stage_number;
  o.fuel_expended_kg = vt.fuel_expended_kg;
  o.eta_deg = vt.eta_rad * kRadToDeg;
  o.zeta_deg = vt.zeta_rad * kRadToDeg;
  o.eta_cmd_deg = vt.eta_cmd_rad * kRadToDeg;
  o.zeta_cmd_deg = vt.zeta_cmd_rad * kRadToDeg;
  o.rcs_roll = rcs[0];
  o.rcs_pitch = rcs[1];
  o.rcs_yaw = rcs[2];
  o.load_factor_g = -e.f_sp_B.z() / core::kG0;
  o.lateral_g = e.f_sp_B.y() / core::kG0;
  o.axial_g = e.f_sp_B.x() / core::kG0;
  o.alpha_total_deg = vt.alpha_total_rad * kRadToDeg;
  o.phi_aero_deg = vt.phi_aero_rad * kRadToDeg;
  o.wind_n_mps = e.v_WE_D.x();
  o.wind_e_mps = e.v_WE_D.y();
  o.wind_d_mps = e.v_WE_D.z();
  o.gust_mps = u.v_gust_B_mps.norm();
  return o;
}

}  // namespace rocket6::sim
