// Smoke: every shipped scenario runs to completion with floating-point traps on (invalid,
// divide-by-zero, overflow), so a NaN or an infinity anywhere stops the test at its source.
#include <gtest/gtest.h>

#include <cfenv>
#include <filesystem>

#include "sanitized.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6 {
namespace {

namespace fs = std::filesystem;

class FpTraps {
 public:
  FpTraps() { feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW); }
  ~FpTraps() { fedisableexcept(FE_ALL_EXCEPT); }
};

void RunToCompletion(const std::string& file, const std::vector<std::string>& sets) {
  const scenario::LoadedScenario l =
      scenario::LoadScenario(file, testing_support::FastUnderSanitizers(sets));
  FpTraps traps;
  sim::VehicleSim sim(l.scenario, nullptr);
  sim.RunToEnd();
  EXPECT_EQ(sim.status(), sim::RunStatus::kCompleted) << file << ": " << sim.failure_reason();
}

TEST(Smoke, EveryShippedScenarioRunsWithFloatingPointTraps) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(ROCKET6_SOURCE_DIR "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    RunToCompletion(e.path().string(), {});
    ++n;
  }
  EXPECT_GE(n, 6);
}

// The weather deck's atmosphere and wind with both turbulence models through stage-1 burn-out.
TEST(Smoke, BallisticWithWeatherDeckAndTurbulence) {
  const std::vector<std::string> weather = {
      "atmosphere.model=table",  "atmosphere.file=../data/slv/weather_wallops.yaml",
      "wind.model=weather_deck", "wind.file=../data/slv/weather_wallops.yaml",
      "wind.smoothing_time_s=1", "simulation.end_time_s=70"};
  auto dryden = weather;
  dryden.push_back("turbulence.model=dryden");
  RunToCompletion(ROCKET6_SOURCE_DIR "/scenarios/slv_ballistic.yaml", dryden);
  auto mil = weather;
  mil.push_back("turbulence.model=mil_dryden");
  RunToCompletion(ROCKET6_SOURCE_DIR "/scenarios/slv_ballistic.yaml", mil);
}

}  // namespace
}  // namespace rocket6
