#include "output/run_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rocket6::output {

const char* OutcomeName(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kTargetNotReached:
      return "target_not_reached";
    case RunOutcome::kEnvelopeExceeded:
      return "envelope_exceeded";
    case RunOutcome::kFailed:
      return "failed";
    case RunOutcome::kInvalidDraw:
      return "invalid_draw";
    case RunOutcome::kError:
      return "error";
  }
  return "error";
}

int ExitStatusOf(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return 0;
    case RunOutcome::kFailed:
      return 3;
    case RunOutcome::kTargetNotReached:
      return 4;
    case RunOutcome::kEnvelopeExceeded:
      return 5;
    case RunOutcome::kInvalidDraw:
      return 2;
    case RunOutcome::kError:
      return 1;
  }
  return 1;
}

int ExitStatusOfRuns(const std::vector<RunOutcome>& outcomes) {
  int status = 0;
  for (const RunOutcome o : outcomes) {
    const int code = ExitStatusOf(o);
    if (status != kExitRunFailed && code > status) status = code;
    if (code == kExitRunFailed) status = kExitRunFailed;
  }
  return status;
}

int ExitStatusOfCampaign(int64_t not_completed) {
  return not_completed > 0 ? kExitSomeRunsNotCompleted : 0;
}

int ExitStatusOfError(const std::exception& e) {
  const bool input = dynamic_cast<const core::InputError*>(&e) != nullptr ||
                     dynamic_cast<const core::OutputError*>(&e) != nullptr;
  return input ? kExitInputError : kExitError;
}

std::string ExceededNames(const sim::EnvelopeReport& e) {
  std::string s;
  for (const auto& x : e.exceeded) {
    if (!s.empty()) s += ';';
    s += sim::EnvelopeLimitName(x.limit);
  }
  return s;
}

namespace {

// The envelope's verdict on a run that otherwise completed.
void CheckEnvelope(const sim::EnvelopeReport& e, RunRecord& r) {
  if (e.exceeded.empty()) return;
  r.outcome = RunOutcome::kEnvelopeExceeded;
  std::string why;
  for (const auto& x : e.exceeded) {
    if (!why.empty()) why += "; ";
    why += fmt::format("{} {:.4g} > {:.4g} first at t = {:.3f} s", sim::EnvelopeLimitName(x.limit),
                       x.worst, x.limit_value, x.first_time_s);
  }
  r.reason = "left the flight envelope: " + why;
}

}  // namespace

void RecordOutcome(const sim::Scenario& scenario, const sim::VehicleSim& sim, RunRecord& r) {
  const sim::Observation o = sim.Observe();
  r.envelope = sim.envelope().Report();
  r.final_radius_m = o.dbi_m;
  r.final_speed_mps = o.dvbi_mps;
  r.final_fpa_deg = o.fpa_inertial_deg;
  {
    double pulses = 0.0, propellant = 0.0, deflection = 0.0, rms = 0.0;
    std::optional<double> shortest;
    for (const auto& t : sim.rcs_tally()) {
      for (const auto n : t.pulses) pulses = std::max(pulses, static_cast<double>(n));
      for (const double w : t.min_pulse_s) {
        if (w > 0.0) shortest = shortest ? std::min(*shortest, w) : w;
      }
      propellant += t.PropellantKg();
    }
    for (const auto& p : sim.pointing_tally()) {
      deflection = std::max(deflection, p.max_deflection_rad * core::kRadToDeg);
      if (p.samples > 0) {
        rms =
            std::max(rms, std::sqrt(p.pointing_error_sq_sum_rad2 / static_cast<double>(p.samples)) *
                              core::kRadToDeg);
      }
    }
    r.rcs_pulses_max = pulses;
    if (scenario.control.rcs_thrusters.enabled) {
      r.rcs_propellant_kg = propellant;
      r.rcs_min_pulse_s = shortest;
    }
    r.max_nozzle_deflection_deg = deflection;
    r.pointing_error_rms_deg = rms;
  }
  if (sim.status() == sim::RunStatus::kFailed) {
    r.outcome = RunOutcome::kFailed;
    r.reason = sim.failure_reason();
    return;
  }
  if (const auto& in = sim.insertion()) {
    r.insertion = in;
    r.final_radius_m = in->radius_m;
    r.final_speed_mps = in->inertial_speed_mps;
    r.final_fpa_deg = in->flight_path_angle_deg;
    const bool finite = std::isfinite(in->radius_error_m) && std::isfinite(in->speed_error_mps) &&
                        std::isfinite(in->flight_path_angle_error_deg);
    r.outcome = finite ? RunOutcome::kCompleted : RunOutcome::kFailed;
    if (!finite) {
      r.reason = "non-finite insertion errors";
      return;
    }
    // A cut-off outside the tolerance (guidance ran out of fuel or time) missed the target.
    const auto& tol = scenario.guidance.tolerance;
    if (std::abs(in->radius_error_m) > tol.radius_m ||
        std::abs(in->speed_error_mps) > tol.speed_mps ||
        std::abs(in->flight_path_angle_error_deg) > tol.flight_path_angle_deg ||
        (scenario.guidance.ltg.plane &&
         std::abs(in->inclination_error_deg) > tol.inclination_deg)) {
      r.outcome = RunOutcome::kTargetNotReached;
      r.reason = fmt::format(
          "cut-off at t = {:.3f} s outside the guidance tolerance: still missing radius {:.1f} m, "
          "speed {:.2f} m/s, flight path angle {:.4f} deg{}",
          in->time_s, in->radius_error_m, in->speed_error_mps, in->flight_path_angle_error_deg,
          scenario.guidance.ltg.plane
              ? fmt::format(", inclination {:.4f} deg", in->inclination_error_deg)
              : std::string());
      return;
    }
    CheckEnvelope(*r.envelope, r);
    return;
  }
  if (scenario.guidance.configured) {
    r.outcome = RunOutcome::kTargetNotReached;
    r.shortfall = sim.last_burnout();
    if (const auto& s = r.shortfall) {
      r.reason = fmt::format(
          "no boost engine cut-off: at the last stage's burn-out (t = {:.3f} s) still missing "
          "radius {:.1f} m, speed {:.2f} m/s, flight path angle {:.4f} deg",
          s->time_s, s->radius_error_m, s->speed_error_mps, s->flight_path_angle_error_deg);
    } else {
      r.reason = fmt::format("no boost engine cut-off by the end of the run at t = {} s", o.time_s);
    }
    return;
  }
  r.outcome = RunOutcome::kCompleted;
  CheckEnvelope(*r.envelope, r);
}

}  // namespace rocket6::output
