// libFuzzer target: the CADAC table-deck reader (cadac/cadac_tables) on arbitrary bytes.
// Every input must either parse or be refused with core::InputError; anything else (a crash,
// a sanitizer report, another exception, a hang) is a bug. A deck that parses is converted to
// a rocket6 table file where it has the tables of a known deck, and that file must read back
// (the converters' promise).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "cadac/cadac_tables.hpp"
#include "cadac/deck_convert.hpp"
#include "core/error.hpp"
#include "scenario/table_files.hpp"

namespace {

// Converts the deck as kind when it has that kind's tables; the result must read back.
void CheckConversion(const rocket6::cadac::CadacTableDeck& deck, rocket6::cadac::DeckKind kind) {
  std::string yaml;
  try {
    yaml = rocket6::cadac::ConvertDeckToYaml(deck, kind, "fuzz.asc");
  } catch (const rocket6::core::InputError&) {
    return;  // not this kind of deck
  }
  try {
    rocket6::scenario::ParseTableFile(yaml, "converted.yaml");
  } catch (const rocket6::core::InputError& e) {
    std::fprintf(stderr, "converted deck does not read back: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rocket6::cadac::CadacTableDeck deck =
        rocket6::cadac::ParseCadacTableDeck(text, "fuzz.asc");
    CheckConversion(deck, rocket6::cadac::DeckKind::kSlvAero);
    CheckConversion(deck, rocket6::cadac::DeckKind::kWallopsWeather);
  } catch (const rocket6::core::InputError&) {
    // A refusal with a message: what bad input must get.
  }
  return 0;
}
