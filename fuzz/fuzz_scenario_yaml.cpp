// libFuzzer target: the scenario loader (scenario/scenario_loader) on arbitrary bytes, through a
// scenario file as `rocket6 run` reads it. Every input must either load or be refused with
// core::InputError; anything else (a crash, a sanitizer report, another exception, a hang) is
// a bug. A scenario that loads must load again from its effective configuration (the promise
// of scenario_effective.yaml).
//
// Leading lines "#set: path=value" of an input are applied as --set overrides, so that the
// fuzzer reaches ApplyOverrides too. The scenario file lies in WORK/scenarios/ with WORK/data
// linking to fuzz/data (ROCKET6_FUZZ_DATA_DIR), whose small tables stand in for data/ so
// that the seeds' "../data/slv/..." paths resolve and each input loads quickly.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "fuzz_files.hpp"
#include "scenario/scenario_loader.hpp"

namespace {

namespace fs = std::filesystem;

std::string g_scenario;   // WORK/scenarios/input.yaml
std::string g_effective;  // WORK/scenarios/effective.yaml

// The "#set: path=value" lines at the start of text, as --set overrides.
std::vector<std::string> Overrides(std::string_view text) {
  constexpr std::string_view kPrefix = "#set: ";
  std::vector<std::string> out;
  while (text.substr(0, kPrefix.size()) == kPrefix && out.size() < 8) {
    const auto nl = text.find('\n');
    out.emplace_back(text.substr(kPrefix.size(), nl == std::string_view::npos
                                                     ? std::string_view::npos
                                                     : nl - kPrefix.size()));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const fs::path work = rocket6::fuzz::MakeWorkDir("rocket6_fuzz_scenario_");
  fs::create_directory(work / "scenarios");
  fs::create_directory_symlink(ROCKET6_FUZZ_DATA_DIR, work / "data");
  g_scenario = (work / "scenarios" / "input.yaml").string();
  g_effective = (work / "scenarios" / "effective.yaml").string();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rocket6::fuzz::WriteFile(g_scenario, text);
  std::string effective;
  // No ascent design: it flies the vehicle 19 times (0.7 s in release, beyond the 10 s
  // per-input limit under the sanitizers), flight and not reading, which the tests cover.
  rocket6::scenario::LoadOptions options;
  options.design_ascent = false;
  try {
    const rocket6::scenario::LoadedScenario loaded =
        rocket6::scenario::LoadScenario(g_scenario, Overrides(text), options);
    effective = rocket6::scenario::EmitYaml(loaded.effective);
  } catch (const rocket6::core::InputError&) {
    return 0;  // a refusal with a message: what bad input must get
  }
  rocket6::fuzz::WriteFile(g_effective, effective);
  try {
    rocket6::scenario::LoadScenario(g_effective, {}, options);
  } catch (const rocket6::core::InputError& e) {
    std::fprintf(stderr, "the effective configuration does not load back: %s\n", e.what());
    std::abort();
  }
  return 0;
}
