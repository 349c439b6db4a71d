#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "cadac/cadac_tables.hpp"
#include "scenario/table_files.hpp"

namespace rocket6::cadac {

/// The CADAC decks rocket6 knows how to convert, each with its table names and units.
enum class DeckKind {
  kSlvAero,         ///< aero_deck_SLV.asc: 18 tables vs Mach (and total alpha), MODELS.md 9.3
  kWallopsWeather,  ///< weather_deck_Wallops.asc: 5 tables vs altitude, MODELS.md 9.4
};

/// The deck's tables as a rocket6 table file (scenario/table_files.hpp): names, breakpoints and
/// values unchanged (each number written in the shortest form that reads back to the same
/// double), with axis names, units and descriptions added for this kind of deck.
/// source_name is recorded as header.source_file (pass the deck's file name, not its path,
/// so that the output does not depend on where the deck lies).
/// Throws core::InputError (at the deck's file and the table's line) when the deck does not
/// have exactly this kind's tables with their dimensions.
std::string ConvertDeckToYaml(const CadacTableDeck& deck, DeckKind kind,
                              std::string_view source_name);

/// A table file of either format: a file named *.asc is a CADAC table deck (an AERO_DECK of
/// the SLV's tables or a WEATHER_DECK, told apart by their table names), read into the tables
/// ConvertDeckToYaml's file holds (DeckTableSet); any other is a rocket6 table file
/// (scenario::LoadTableFile).
/// What a scenario or a deck names as its aero deck or weather table may be either.
scenario::TableSet ReadTablesOrCadacDeck(const std::string& file);

/// The deck's tables as ReadTablesOrCadacDeck gives them for a deck of this kind: what
/// scenario::ParseTableFile(ConvertDeckToYaml(deck, kind, name), file) gives, with name the
/// file name of file, but built from the numbers themselves and with each table's line the
/// deck's. Throws as ConvertDeckToYaml.
scenario::TableSet DeckTableSet(const CadacTableDeck& deck, DeckKind kind, const std::string& file);

/// Reads the CADAC deck deck_file, converts it and writes out_file atomically (a temporary
/// file beside it, renamed into place; nothing is written when anything fails).
/// Returns the number of tables written. Bad input throws core::InputError; failure to write
/// throws std::runtime_error.
std::size_t ConvertDeckFile(DeckKind kind, const std::string& deck_file,
                            const std::string& out_file);

/// convert-aero-deck, convert-weather-deck: ConvertDeckFile, and a line on stdout saying what
/// was written. Returns the exit status (0).
int ConvertDeckCommand(DeckKind kind, const std::string& deck_file, const std::string& out_file);

}  // namespace rocket6::cadac
