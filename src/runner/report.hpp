// What a run says on the console when it has finished.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "runner/runner.hpp"

namespace rocket6::runner {

/// The run's events, final state, insertion and orbit, its speed, and where its outputs are.
void PrintRunSummary(std::FILE* out, const Flight& flight, const std::string& dir);

/// A flight's progress on a terminal: one line redrawn in place (simulated time against the
/// scenario's end time, the stage, the wall time), drawn only once the flight has taken half a
/// second and at most every 0.2 s, so that short runs show nothing; erased by Finish.
class RunProgress {
 public:
  RunProgress(std::FILE* out, double end_time_s);
  void Update(const sim::VehicleSim& sim);
  void Finish();

 private:
  std::FILE* out_;
  double end_time_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace rocket6::runner
