#include "sim/compatibility.hpp"

#include "sim/scenario.hpp"

namespace rocket6::sim {
namespace {

// The SLV's own ways, for a switch that changes its aerodynamics or gain schedule.
vehicle::SlvOriginalWays* SlvWays(Scenario& s) {
  auto* slv = std::get_if<dynamics::SlvModel>(&s.plant.vehicle);
  return slv != nullptr ? &slv->params.original : nullptr;
}

const char* OnlyTheSlv(const Scenario& s) {
  return std::holds_alternative<dynamics::SlvModel>(s.plant.vehicle)
             ? nullptr
             : "changes the SLV's aerodynamics or gain schedule, and this scenario's vehicle is "
               "not the SLV (vehicle.model: slv)";
}

const char* OnlyUs76Standard(const Scenario& s) {
  if (s.plant.atmosphere != dynamics::AtmosphereModel::kUs76) {
    return "changes the US76 atmosphere, and this scenario flies another (atmosphere.model is "
           "not us76)";
  }
  return s.plant.us76_isothermal_top
             ? "contradicts atmosphere.above_86km: isothermal (the original's vacuum above "
               "84852 m, or the isothermal top layer: give one)"
             : nullptr;
}

}  // namespace

const std::array<CompatibilitySwitch, kCompatibilitySwitchCount> kCompatibilitySwitches = {{
    {"autopilot_derivatives_at_alpha", 8,
     [](Scenario& s, bool on) {
       if (auto* w = SlvWays(s)) w->autopilot_derivatives_at_alpha = on;
     },
     OnlyTheSlv},
    {"aero_roll_angle_dangling_else", 5,
     [](Scenario& s, bool on) {
       if (auto* w = SlvWays(s)) w->aero_roll_angle_dangling_else = on;
     },
     OnlyTheSlv},
    {"pitch_damping_rate_in_deg", 6,
     [](Scenario& s, bool on) {
       if (auto* w = SlvWays(s)) w->pitch_damping_rate_in_deg = on;
     },
     OnlyTheSlv},
    {"yaw_gain_dnb", 9, [](Scenario& s, bool on) { s.control.autopilot.yaw_gain_dnb = on; }},
    // The trigger's parameters are the control's and, once resolved, the initial mode's.
    {"rcs_original_trigger", 10,
     [](Scenario& s, bool on) {
       s.control.rcs_trigger.rcs_original_trigger = on;
       s.initial_mode.rcs_trigger.rcs_original_trigger = on;
     }},
    {"rcs_euler_angle_errors", 11,
     [](Scenario& s, bool on) { s.control.rcs_euler_angle_errors = on; }},
    {"air_data_lag_one_step", 36, [](Scenario& s, bool on) { s.plant.air_data_lag_one_step = on; }},
    {"us76_vacuum_above_84852_m", 3,
     [](Scenario& s, bool on) { s.plant.us76_vacuum_above_84852_m = on; }, OnlyUs76Standard},
    {"gravity_j2_north_reversed", 37,
     [](Scenario& s, bool on) { s.plant.gravity_j2_north_reversed = on; }},
    {"ltg_series_integrals", 20,
     [](Scenario& s, bool on) { s.guidance.ltg.ltg_series_integrals = on; }},
    {"ltg_cutoff_ten_steps", 22,
     [](Scenario& s, bool on) { s.guidance.ltg.ltg_cutoff_ten_steps = on; }},
    {"ltg_oblique_range_to_go", 35,
     [](Scenario& s, bool on) { s.guidance.ltg.ltg_oblique_range_to_go = on; }},
    {"ltg_coast_as_burn", 38, [](Scenario& s, bool on) { s.guidance.ltg.ltg_coast_as_burn = on; }},
}};

CompatibilitySettings OriginalProfile() {
  CompatibilitySettings c;
  c.fill(true);
  return c;
}

void ApplyCompatibility(const CompatibilitySettings& settings, Scenario& s) {
  for (std::size_t i = 0; i < kCompatibilitySwitches.size(); ++i) {
    kCompatibilitySwitches[i].set(s, settings[i]);
  }
}

}  // namespace rocket6::sim
