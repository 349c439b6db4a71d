// Lighter flights under the sanitizers. In the AddressSanitizer + UBSan build (make
// test-sanitize) a flight costs ten to twenty times what it costs in Release; tests/CMakeLists.txt
// sets ROCKET6_SANITIZED=1 for that build's tests. There a test that flies a whole ascent only
// to look for memory and undefined-behaviour errors, or whose checks hold at the fast setting
// too, flies it at the fast setting (5 ms, Heun: the same models, events and code paths, a
// tenth of the steps; docs/performance.md shows it keeps the guidance goal). The Release
// suite (make test) flies every test as written (issue 26).
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

namespace rocket6::testing_support {

inline bool Sanitized() {
  const char* v = std::getenv("ROCKET6_SANITIZED");
  return v != nullptr && std::string(v) == "1";
}

// `sets` after the fast setting under the sanitizers (so that a test's own step wins);
// unchanged otherwise.
// Under the sanitizers the gravity turn's kick is given (the ideal ascent's design, docs/ascent.md)
// instead of designed at each load: the design's 19 pre-flight flights cost seconds there, and
// tests/unit/test_ascent_design.cpp designs under every build.
inline std::vector<std::string> FastUnderSanitizers(std::vector<std::string> sets) {
  if (Sanitized()) {
    sets.insert(sets.begin(),
                {"simulation.step_s=0.005", "control.period_s=0.005", "simulation.integrator=heun",
                 "control.gravity_turn.kick_pitch_deg=62.2"});
  }
  return sets;
}

// `sets` with the gravity turn's kick given under the sanitizers (the step as the test sets it);
// unchanged otherwise.
inline std::vector<std::string> KickGivenUnderSanitizers(std::vector<std::string> sets) {
  if (Sanitized()) sets.push_back("control.gravity_turn.kick_pitch_deg=62.2");
  return sets;
}

// The overrides that halve the integration step a test flies, the control period kept (it
// follows the step unless set): the scenarios' 1 ms to 0.5 ms, or under the sanitizers the
// fast setting's 5 ms to 2.5 ms.
inline std::vector<std::string> HalfStep() {
  if (Sanitized()) return {"simulation.step_s=0.0025", "control.period_s=0.005"};
  return {"simulation.step_s=0.0005", "control.period_s=0.001"};
}

}  // namespace rocket6::testing_support
