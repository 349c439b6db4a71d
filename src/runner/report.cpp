#include "runner/report.hpp"

#include <fmt/format.h>

#include "core/constants.hpp"

namespace rocket6::runner {

void PrintRunSummary(std::FILE* out, const Flight& flight, const std::string& dir) {
  const sim::Scenario& s = flight.run->scenario;
  const sim::VehicleSim& sim = *flight.sim;
  const double wall_s = flight.wall_time_s;
  const auto o = sim.Observe();
  // The headline is the run's outcome (runs.csv's status), not only the simulation's: a run
  // that ends without a cut-off or outside the envelope says so here.
  const output::RunRecord& rec = flight.record;
  fmt::print(out, "rocket6: {} — {}{}\n", s.name, output::OutcomeName(rec.outcome),
             rec.reason.empty() ? "" : ": " + rec.reason);
  if (const auto& plane = s.guidance.ltg.plane) {
    // The azimuth the mission step designed for the target plane (summary.json's too).
    fmt::print(
        out,
        "  launch azimuth {:.4f} deg over the rotating Earth, for the {:g} deg plane's {} pass\n",
        s.initial.euler_BD.psi_rad * core::kRadToDeg, plane->inclination_rad * core::kRadToDeg,
        plane->direction == gnc::PlaneDirection::kNorthbound ? "northbound" : "southbound");
  }
  if (rec.envelope) {
    // Each peak with the limit that applies to it: alpha's only while q-bar is high enough.
    const auto& e = *rec.envelope;
    const sim::EnvelopeLimits& l = s.envelope;
    const auto limit = [](const std::optional<double>& v, double scale, const char* unit) {
      return v ? fmt::format(" (limit {:.4g}{})", *v * scale, unit) : std::string();
    };
    fmt::print(out,
               "  envelope: alpha {:.2f} deg at {:.2f} s while q-bar >= {:g} Pa{}, q-bar alpha "
               "{:.1f} kPa deg at {:.2f} s{}, normal load {:.2f} g at {:.2f} s{}, body rate "
               "{:.2f} deg/s at {:.2f} s{}\n",
               e.alpha_total_high_qbar_deg.value, e.alpha_total_high_qbar_deg.time_s,
               l.alpha_qbar_threshold_pa, limit(l.alpha_total_max_rad, core::kRadToDeg, " deg"),
               e.qbar_alpha_kpadeg.value, e.qbar_alpha_kpadeg.time_s,
               limit(l.qbar_alpha_max_parad, 1e-3 * core::kRadToDeg, " kPa deg"),
               e.normal_load_g.value, e.normal_load_g.time_s, limit(l.load_factor_max_g, 1.0, " g"),
               e.body_rate_degps.value, e.body_rate_degps.time_s,
               limit(l.body_rate_max_radps, core::kRadToDeg, " deg/s"));
  }
  for (const auto& e : sim.events()) {
    // The sequence entry a happening fired (or that made it) after its time: one line each.
    fmt::print(out, "  event {:<18} t = {:10.4f} s{}\n", e.name, e.time_s,
               e.sequence.empty() ? std::string() : "  sequence " + e.sequence);
  }
  fmt::print(out, "  final: t {:.3f} s  alt {:.3f} m  lat {:.8f} deg  lon {:.8f} deg\n", o.time_s,
             o.alt_m, o.lat_deg, o.lon_deg);
  fmt::print(out, "         v_NED [{:.4f}, {:.4f}, {:.4f}] m/s  |v_BI| {:.4f} m/s  mach {:.4f}\n",
             o.vn_mps, o.ve_mps, o.vd_mps, o.dvbi_mps, o.mach);
  fmt::print(out,
             "         euler psi/theta/phi [{:.4f}, {:.4f}, {:.4f}] deg  pqr [{:.4f}, {:.4f}, "
             "{:.4f}] deg/s\n",
             o.psi_deg, o.theta_deg, o.phi_deg, o.p_degps, o.q_degps, o.r_degps);
  if (const auto& in = sim.insertion()) {
    fmt::print(out, "  *** Boost engine cut-off time = {:.4f} s ***\n", in->time_s);
    fmt::print(out,
               "  Orbital position = {:.3f} m  Inertial speed = {:.4f} m/s  Flight path angle = "
               "{:.6f} deg\n",
               in->radius_m, in->inertial_speed_mps, in->flight_path_angle_deg);
    fmt::print(out,
               "  Position error = {:.4f} m  Speed error = {:.5f} m/s  Angle error = {:.6f} deg\n",
               in->radius_error_m, in->speed_error_mps, in->flight_path_angle_error_deg);
    fmt::print(out, "  Cut-off altitude = {:.3f} km (geodetic); fuel left {:.1f} kg\n",
               in->altitude_m / 1e3, in->fuel_remaining_kg);
    // Radii from the Earth's centre; altitudes of the apsis points above the ellipsoid.
    fmt::print(out,
               "  Orbit{}: perigee radius {:.3f} km (altitude {:.3f} km), apogee radius {:.3f} km "
               "(altitude {:.3f} km), inclination {:.4f} deg\n",
               in->suborbital ? " (suborbital: the perigee lies below the surface)" : "",
               in->perigee_radius_m / 1e3, in->perigee_altitude_m / 1e3, in->apogee_radius_m / 1e3,
               in->apogee_altitude_m / 1e3, in->inclination_deg);
    if (in->impact) {
      fmt::print(out,
                 "  Impact on the two-body trajectory (no drag): t = {:.1f} s at lat {:.4f} deg, "
                 "lon {:.4f} deg\n",
                 in->impact->time_s, in->impact->lat_rad * core::kRadToDeg,
                 in->impact->lon_rad * core::kRadToDeg);
    }
  } else if (s.guidance.configured) {
    fmt::print(out, "  no boost engine cut-off: guidance did not reach its target\n");
  }
  fmt::print(out, "  {} steps of {} s in {:.3f} s wall ({:.0f} simulated s per wall s)\n",
             sim.steps(), s.run.step.Seconds(), wall_s, wall_s > 0 ? o.time_s / wall_s : 0.0);
  fmt::print(out, "  outputs: {}/{{trajectory.csv, summary.json, scenario_effective.yaml}}\n", dir);
}

}  // namespace rocket6::runner

namespace rocket6::runner {

RunProgress::RunProgress(std::FILE* out, double end_time_s)
    : out_(out), end_time_s_(end_time_s), start_(std::chrono::steady_clock::now()) {}

void RunProgress::Update(const sim::VehicleSim& sim) {
  const auto now = std::chrono::steady_clock::now();
  const double wall_s = std::chrono::duration<double>(now - start_).count();
  if (wall_s < 0.5 || now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  const double t = sim.time().Seconds();
  // The run ends at its end time at the latest (cut-off or impact come earlier).
  fmt::print(out_,
             "\r\x1b[Krocket6 run: t = {:.1f} s of at most {:.0f} s ({:.0f} %), stage {}, {:.1f} s",
             t, end_time_s_, end_time_s_ > 0 ? 100.0 * t / end_time_s_ : 0.0, sim.mode().stage + 1,
             wall_s);
  std::fflush(out_);
}

void RunProgress::Finish() {
  if (!drawn_) return;
  fmt::print(out_, "\r\x1b[K");
  std::fflush(out_);
}

}  // namespace rocket6::runner
