#pragma once

#include <array>

#include "dynamics/plant.hpp"

namespace rocket6::sim {

/// What the recorder shows of one instant, in output units (the unit is in each name).
struct Observation {
  double time_s, alt_m, lat_deg, lon_deg;
  double vn_mps, ve_mps, vd_mps;
  double psi_deg, theta_deg, phi_deg;
  double p_degps, q_degps, r_degps;
  double rho_kgpm3, pressure_pa, temperature_k, sound_speed_mps;
  double mach, qbar_pa, alpha_deg, beta_deg, airspeed_mps;
  double dvbe_mps, dvbi_mps, dbi_m, gravity_mps2;
  double x_I_m, y_I_m, z_I_m;
  double fpa_deg, fpa_inertial_deg, heading_deg;  ///< flight path angles wrt Earth / inertial
  double mass_kg, thrust_n, stage, fuel_expended_kg;
  double eta_deg, zeta_deg, eta_cmd_deg, zeta_cmd_deg;  ///< nozzle deflections and commands
  double rcs_roll, rcs_pitch, rcs_yaw;                  ///< thruster states, -1, 0, +1
  /// Angle between the thrust direction the attitude control commands and the air-relative
  /// velocity (VehicleSim::ObserveAt sets it; 0 without air).
  double steer_angle_deg = 0;
  double load_factor_g, lateral_g, axial_g;  ///< specific force -f_z, f_y, f_x in g
  double alpha_total_deg, phi_aero_deg;
  double wind_n_mps, wind_e_mps, wind_d_mps, gust_mps;
  // Navigation (all 0 with an ideal INS): INS errors (computed minus true, inertial axes) as of
  // the last navigation task, the GPS filter after its last update, star fixes so far.
  double nav_pos_err_m = 0, nav_vel_err_mps = 0, nav_tilt_err_mrad = 0;
  double nav_dx_m = 0, nav_dy_m = 0, nav_dz_m = 0;
  double nav_dvx_mps = 0, nav_dvy_mps = 0, nav_dvz_mps = 0;
  double nav_tilt_x_mrad = 0, nav_tilt_y_mrad = 0, nav_tilt_z_mrad = 0;
  double gps_updates = 0, gps_gdop = 0;
  double gps_sig_x_m = 0, gps_sig_y_m = 0, gps_sig_z_m = 0;
  double gps_sig_vx_mps = 0, gps_sig_vy_mps = 0, gps_sig_vz_mps = 0;
  double gps_sig_clock_m = 0, gps_sig_drift_mps = 0;
  double gps_res_pr1_m = 0, gps_res_pr2_m = 0, gps_res_pr3_m = 0, gps_res_pr4_m = 0;
  double gps_res_rr1_mps = 0, gps_res_rr2_mps = 0, gps_res_rr3_mps = 0, gps_res_rr4_mps = 0;
  double star_fixes = 0;
};

/// The observation of the state s at time t_s under the held inputs u. rcs: thruster
/// states (roll, pitch, yaw) of the RCS task.
Observation Observe(double t_s, const dynamics::ContinuousState& s, const dynamics::PlantParams& p,
                    const dynamics::PlantInputs& u, const std::array<int, 3>& rcs);

}  // namespace rocket6::sim
