// What a run says on the console when it has finished.
#pragma once

#include <cstdio>
#include <string>

#include "runner/runner.hpp"

namespace rocket6::runner {

/// The run's events, final state, insertion and orbit, its speed, and where its outputs are.
void PrintRunSummary(std::FILE* out, const Flight& flight, const std::string& dir);

}  // namespace rocket6::runner
