#include "output/run_record.hpp"

#include <fmt/format.h>

#include <cmath>

namespace rocket6::output {

const char* OutcomeName(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kNoBeco:
      return "no_beco";
    case RunOutcome::kFailed:
      return "failed";
    case RunOutcome::kInvalidDraw:
      return "invalid_draw";
    case RunOutcome::kError:
      return "error";
  }
  return "error";
}

void RecordOutcome(const sim::Scenario& scenario, const sim::VehicleSim& sim, RunRecord& r) {
  const sim::Observation o = sim.Observe();
  r.final_radius_m = o.dbi_m;
  r.final_speed_mps = o.dvbi_mps;
  r.final_fpa_deg = o.fpa_inertial_deg;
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
    if (!finite) r.reason = "non-finite insertion errors";
    return;
  }
  if (scenario.guidance.configured) {
    r.outcome = RunOutcome::kNoBeco;
    r.reason = fmt::format("no boost engine cut-off by the end of the run at t = {} s", o.time_s);
    return;
  }
  r.outcome = RunOutcome::kCompleted;
}

}  // namespace rocket6::output
