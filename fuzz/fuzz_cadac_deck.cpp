// libFuzzer target: the CADAC input-deck reader (cadac/cadac_deck) on arbitrary bytes, the way
// `rocket6 run DECK.asc` reads a deck: translate it, then load each vehicle's translation with
// the strict scenario loader. Every input must either load or be refused with
// core::InputError; anything else (a crash, a sanitizer report, another exception, a hang) is
// a bug. A deck the strict reader refuses is read again with --lenient, so that the warning
// paths are reached too.
//
// The deck's AERO_DECK and WEATHER_DECK files map to ROCKET6_FUZZ_DATA_DIR (fuzz/data), whose
// small tables stand in for data/, so that each input loads quickly.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "cadac/cadac_deck.hpp"
#include "core/error.hpp"
#include "fuzz_files.hpp"

namespace {

namespace fs = std::filesystem;

std::string g_deck;  // WORK/input.asc

// Imports the deck and loads (at most four of) its vehicles; false when refused.
bool ImportAndLoad(bool lenient) {
  rocket6::cadac::CadacImportOptions options;
  options.lenient = lenient;
  options.data_dir = ROCKET6_FUZZ_DATA_DIR;
  try {
    const rocket6::cadac::CadacDeck deck = rocket6::cadac::ImportCadacDeck(g_deck, options);
    for (std::size_t v = 0; v < deck.vehicles.size() && v < 4; ++v) {
      rocket6::cadac::LoadCadacScenario(deck, v, {});
    }
  } catch (const rocket6::core::InputError&) {
    return false;  // a refusal with a message: what bad input must get
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const fs::path work = rocket6::fuzz::MakeWorkDir("rocket6_fuzz_deck_");
  g_deck = (work / "input.asc").string();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rocket6::fuzz::WriteFile(g_deck, std::string_view(reinterpret_cast<const char*>(data), size));
  if (!ImportAndLoad(false)) ImportAndLoad(true);
  return 0;
}
