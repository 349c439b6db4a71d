// What one run yields for the outputs: its outcome and the numbers runs.csv and summary.json
// show of it, made once from the flown simulation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/dispersion.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::output {

/// How a run ended, as runs.csv names it.
enum class RunOutcome {
  kCompleted,    ///< reached BECO (or, without guidance, its end)
  kNoBeco,       ///< ended without the guidance cutting the engine off
  kFailed,       ///< the simulation failed (non-finite state or insertion)
  kInvalidDraw,  ///< a drawn value broke a scenario rule (range or a cross-check)
  kError,        ///< any other exception
};
const char* OutcomeName(RunOutcome o);

/// The outcome of one run: everything its runs.csv row shows.
struct RunRecord {
  int64_t index = 0;
  uint64_t seed = 0;
  RunOutcome outcome = RunOutcome::kError;
  std::string reason;                       ///< why, when not completed
  std::optional<sim::Insertion> insertion;  ///< at BECO
  /// The end state: at BECO when there is one, else at the end of the run (inertial).
  std::optional<double> final_radius_m, final_speed_mps, final_fpa_deg;
  std::vector<scenario::DispersedValue> dispersed;
};

/// Fills the outcome, the insertion and the end state of a run from its simulation at the end.
void RecordOutcome(const sim::Scenario& scenario, const sim::VehicleSim& sim, RunRecord& r);

}  // namespace rocket6::output
