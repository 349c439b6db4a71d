// What one run yields for the outputs: its outcome and the numbers runs.csv and summary.json
// show of it, made once from the flown simulation.
#pragma once

#include <cstdint>
#include <exception>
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
  /// The RCS and the nozzle over the run: the most pulses of any stage's axis, the propellant
  /// used by every stage (kg) and the shortest finished pulse (s; both with
  /// control.rcs.thrusters only, the pulse also empty when none finished), the nozzle's largest
  /// deflection (deg) and the largest of the stages' RMS pointing errors while burning (deg).
  std::optional<double> rcs_pulses_max, rcs_propellant_kg, rcs_min_pulse_s,
      max_nozzle_deflection_deg, pointing_error_rms_deg;
  std::vector<scenario::DispersedValue> dispersed;
};

/// The exit statuses of every front end (the command line, rocket6-mpi, the Python module's
/// exit_status), here once: 0 success, 1 another error, 2 bad input or an output that could
/// not be written, 3 to 5 a run's outcome (ExitStatusOf), 6 a campaign's runs not all
/// completed.
inline constexpr int kExitError = 1;
inline constexpr int kExitInputError = 2;
inline constexpr int kExitRunFailed = 3;
inline constexpr int kExitSomeRunsNotCompleted = 6;

/// The exit status of `rocket6 run` for a run's outcome: 0 completed, 3 failed,
/// 4 target_not_reached, 5 envelope_exceeded, 2 invalid_draw, 1 error.
int ExitStatusOf(RunOutcome o);
/// The exit status of several runs flown one after the other (a deck's vehicles): failed (3)
/// if any failed, else the highest of the others.
int ExitStatusOfRuns(const std::vector<RunOutcome>& outcomes);
/// The exit status of a campaign with `not_completed` runs whose outcome was not completed.
int ExitStatusOfCampaign(int64_t not_completed);
/// The exit status of an error caught at a front end's edge: 2 for core::InputError (bad
/// input) and core::OutputError (an output that could not be written), else 1.
int ExitStatusOfError(const std::exception& e);
/// The names of the exceeded limits, joined by ';' (empty inside the envelope).
std::string ExceededNames(const sim::EnvelopeReport& e);

/// Fills the outcome, the insertion and the end state of a run from its simulation at the end.
void RecordOutcome(const sim::Scenario& scenario, const sim::VehicleSim& sim, RunRecord& r);

}  // namespace rocket6::output
