#include "output/fields.hpp"

namespace rocket6::output {
namespace {

template <double sim::Insertion::*kField>
std::optional<double> Insertion(const RunRecord& r) {
  if (!r.insertion) return std::nullopt;
  return (*r.insertion).*kField;
}

template <std::optional<double> RunRecord::*kField>
std::optional<double> Final(const RunRecord& r) {
  return r.*kField;
}

template <double sim::Insertion::*kField>
std::optional<double> Shortfall(const RunRecord& r) {
  if (!r.shortfall) return std::nullopt;
  return (*r.shortfall).*kField;
}

template <sim::EnvelopePeak sim::EnvelopeReport::*kPeak>
std::optional<double> Peak(const RunRecord& r) {
  if (!r.envelope) return std::nullopt;
  return ((*r.envelope).*kPeak).value;
}

std::optional<double> AlphaOutsideTables(const RunRecord& r) {
  if (!r.envelope) return std::nullopt;
  return r.envelope->alpha_outside_tables_s;
}

using In = sim::Insertion;
using Env = sim::EnvelopeReport;
using sim::Observation;

}  // namespace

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

const std::array<ResultField, 32> kResultFields = {{
    {"beco_time_s", "beco_time_s", Insertion<&In::time_s>},
    {nullptr, "radius_m", Insertion<&In::radius_m>},
    {nullptr, "inertial_speed_mps", Insertion<&In::inertial_speed_mps>},
    {nullptr, "flight_path_angle_deg", Insertion<&In::flight_path_angle_deg>},
    {nullptr, "geographic_flight_path_angle_deg", Insertion<&In::geographic_flight_path_angle_deg>},
    // Errors are desired minus achieved, as the original reports them.
    {"radius_error_m", "radius_error_m", Insertion<&In::radius_error_m>},
    {"speed_error_mps", "speed_error_mps", Insertion<&In::speed_error_mps>},
    {"flight_path_angle_error_deg", "flight_path_angle_error_deg",
     Insertion<&In::flight_path_angle_error_deg>},
    // The end state: at BECO when there is one, else at the end of the run.
    {"final_radius_m", nullptr, Final<&RunRecord::final_radius_m>},
    {"final_inertial_speed_mps", nullptr, Final<&RunRecord::final_speed_mps>},
    {"final_flight_path_angle_deg", nullptr, Final<&RunRecord::final_fpa_deg>},
    {nullptr, "perigee_altitude_m", Insertion<&In::perigee_altitude_m>},
    {nullptr, "apogee_altitude_m", Insertion<&In::apogee_altitude_m>},
    {"inclination_deg", "inclination_deg", Insertion<&In::inclination_deg>},
    {"fuel_left_kg", "fuel_remaining_kg", Insertion<&In::fuel_remaining_kg>},
    // Navigation at cut-off: INS errors (computed minus true), magnitudes; the GPS filter's
    // one-sigma uncertainty after its last update.
    {"nav_position_error_m", "navigation.position_error_m", Insertion<&In::nav_position_error_m>},
    {"nav_velocity_error_mps", "navigation.velocity_error_mps",
     Insertion<&In::nav_velocity_error_mps>},
    {"nav_tilt_error_mrad", "navigation.tilt_error_mrad", Insertion<&In::nav_tilt_error_mrad>},
    {nullptr, "navigation.gps_position_sigma_m", Insertion<&In::gps_position_sigma_m>},
    {nullptr, "navigation.gps_velocity_sigma_mps", Insertion<&In::gps_velocity_sigma_mps>},
    // target_not_reached: what was still missing at the last stage's burn-out (desired minus
    // achieved).
    {"shortfall_radius_m", nullptr, Shortfall<&In::radius_error_m>},
    {"shortfall_speed_mps", nullptr, Shortfall<&In::speed_error_mps>},
    {"shortfall_flight_path_angle_deg", nullptr, Shortfall<&In::flight_path_angle_error_deg>},
    // The flight envelope's peaks over the whole run (summary.json's "envelope" has them with
    // their times).
    {"max_alpha_total_deg", nullptr, Peak<&Env::alpha_total_deg>},
    {"max_alpha_total_high_qbar_deg", nullptr, Peak<&Env::alpha_total_high_qbar_deg>},
    {"max_beta_deg", nullptr, Peak<&Env::beta_deg>},
    {"max_qbar_alpha_kpa_deg", nullptr, Peak<&Env::qbar_alpha_kpadeg>},
    {"max_normal_load_g", nullptr, Peak<&Env::normal_load_g>},
    {"max_lateral_load_g", nullptr, Peak<&Env::lateral_load_g>},
    {"max_body_rate_degps", nullptr, Peak<&Env::body_rate_degps>},
    {"max_qbar_pa", nullptr, Peak<&Env::qbar_pa>},
    {"alpha_outside_tables_s", nullptr, AlphaOutsideTables},
}};

}  // namespace rocket6::output
