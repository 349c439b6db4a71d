// What one run yields for the outputs: its outcome and the numbers runs.csv and summary.json
// show of it, made once from the flown simulation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/dispersion.hpp"
#include "sim/envelope.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::output {

/// How a run ended, as runs.csv, summary.json and statistics.json name it. When several
/// apply, the first in this order wins: failed, target_not_reached, envelope_exceeded (the
/// envelope's exceedances are listed in every case).
enum class RunOutcome {
  kCompleted,         ///< reached BECO (or, without guidance, its end) inside the envelope
  kTargetNotReached,  ///< guidance configured, but it never cut the engine off
  kEnvelopeExceeded,  ///< reached BECO (or its end), but left the flight envelope
  kFailed,            ///< the simulation failed (non-finite state or insertion)
  kInvalidDraw,       ///< a drawn value broke a scenario rule (range or a cross-check)
  kError,             ///< any other exception
};
const char* OutcomeName(RunOutcome o);

/// The outcome of one run: everything its runs.csv row shows.
struct RunRecord {
  int64_t index = 0;
  uint64_t seed = 0;
  RunOutcome outcome = RunOutcome::kError;
  std::string reason;                       ///< why, when not completed
  std::optional<sim::Insertion> insertion;  ///< at BECO
  /// target_not_reached: the state against the target at the last stage's burn-out (its
  /// errors are what was still missing, desired minus achieved); empty when it never burned out.
  std::optional<sim::Insertion> shortfall;
  /// The flight envelope over the run (empty for a run that did not fly: invalid_draw, error).
  std::optional<sim::EnvelopeReport> envelope;
  /// The end state: at BECO when there is one, else at the end of the run (inertial).
  std::optional<double> final_radius_m, final_speed_mps, final_fpa_deg;
  std::vector<scenario::DispersedValue> dispersed;
};

/// Fills the outcome, the insertion and the end state of a run from its simulation at the end.
/// The exit status of `rocket6 run` for a run's outcome: 0 completed, 3 failed,
/// 4 target_not_reached, 5 envelope_exceeded (1 and 2 are the command line's own: error, bad
/// input).
int ExitStatusOf(RunOutcome o);
/// The names of the exceeded limits, joined by ';' (empty inside the envelope).
std::string ExceededNames(const sim::EnvelopeReport& e);

void RecordOutcome(const sim::Scenario& scenario, const sim::VehicleSim& sim, RunRecord& r);

}  // namespace rocket6::output
