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

using In = sim::Insertion;

}  // namespace

const std::array<ResultField, 20> kResultFields = {{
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
    {nullptr, "inclination_deg", Insertion<&In::inclination_deg>},
    {"fuel_left_kg", "fuel_remaining_kg", Insertion<&In::fuel_remaining_kg>},
    // Navigation at cut-off: INS errors (computed minus true), magnitudes; the GPS filter's
    // one-sigma uncertainty after its last update.
    {"nav_position_error_m", "navigation.position_error_m", Insertion<&In::nav_position_error_m>},
    {"nav_velocity_error_mps", "navigation.velocity_error_mps",
     Insertion<&In::nav_velocity_error_mps>},
    {"nav_tilt_error_mrad", "navigation.tilt_error_mrad", Insertion<&In::nav_tilt_error_mrad>},
    {nullptr, "navigation.gps_position_sigma_m", Insertion<&In::gps_position_sigma_m>},
    {nullptr, "navigation.gps_velocity_sigma_mps", Insertion<&In::gps_velocity_sigma_mps>},
}};

}  // namespace rocket6::output
