#include "cadac/deck_convert.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <vector>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "scenario/table_files.hpp"

namespace rocket6::cadac {
using config::WriteFileAtomically;
using scenario::kTableFileFormat;
using scenario::LoadTableFile;
using scenario::TableSet;
namespace {

namespace fs = std::filesystem;

struct Axis {
  std::string name;
  std::string unit;
};

// What rocket6 knows about one table of a deck: its meaning and units.
struct TableSpec {
  std::string name;
  std::string description;
  std::string value_unit;
  std::vector<Axis> axes;
};

struct DeckSpec {
  std::string command;  // the rocket6 command that converts this kind, for the file's header
  std::string kind;     // "SLV aero deck"
  std::string known;    // the table names, in short, for messages
  std::string note;
  std::vector<TableSpec> tables;
};

// MODELS.md 9.3: the SLV's DATCOM-derived aerodynamics, per configuration; axial force
// derivative per degree of total angle of attack, pitch damping per radian (of q d / 2V).
DeckSpec SlvAeroSpec() {
  DeckSpec d;
  d.command = "rocket6 convert-aero-deck";
  d.kind = "SLV aero deck";
  d.known =
      "ca0slvN_vs_mach, caaslvN_vs_mach, ca0bslvN_vs_mach, cn0slvN_vs_mach_alpha, "
      "clm0slvN_vs_mach_alpha and clmqslvN_vs_mach for N = 3, 2, 1";
  d.note =
      "Converted by rocket6 (convert-aero-deck) from the CADAC++ ROCKET6G aero deck: table "
      "names, breakpoints and values unchanged; axis names, units and descriptions added from "
      "MODELS.md 9.3. Coefficients are in aeroballistic axes; alpha is the total angle of "
      "attack; the pitching moment is about xcg_ref.";
  const Axis mach{"mach", "-"};
  const Axis alpha{"alpha_deg", "deg"};
  const std::pair<const char*, const char*> configs[] = {{"slv3", "3-stage booster (slv3)"},
                                                         {"slv2", "2 upper stages (slv2)"},
                                                         {"slv1", "1 upper stage (slv1)"}};
  for (const auto& [id, what] : configs) {
    const std::string c = id;
    const std::string w = what;
    d.tables.push_back({"ca0" + c + "_vs_mach", "axial force coefficient, " + w, "-", {mach}});
    d.tables.push_back({"caa" + c + "_vs_mach",
                        "axial force derivative with respect to total angle of attack, " + w,
                        "per_deg",
                        {mach}});
    d.tables.push_back({"ca0b" + c + "_vs_mach",
                        "base axial force coefficient, added while the motor burns, " + w,
                        "-",
                        {mach}});
    d.tables.push_back(
        {"cn0" + c + "_vs_mach_alpha", "normal force coefficient, " + w, "-", {mach, alpha}});
    d.tables.push_back({"clm0" + c + "_vs_mach_alpha",
                        "pitching moment coefficient about xcg_ref, " + w,
                        "-",
                        {mach, alpha}});
    d.tables.push_back({"clmq" + c + "_vs_mach",
                        "pitch damping derivative (per radian of q refd / (2 V)), " + w,
                        "per_rad",
                        {mach}});
  }
  return d;
}

// MODELS.md 9.4: Wallops Island January mean atmosphere and wind vs altitude.
DeckSpec WallopsWeatherSpec() {
  DeckSpec d;
  d.command = "rocket6 convert-weather-deck";
  d.kind = "weather deck";
  d.known = "density, pressure, temperature, speed and direction";
  d.note =
      "Converted by rocket6 (convert-weather-deck) from the CADAC++ ROCKET6G weather deck: table "
      "names, breakpoints and values unchanged; axis names, units and descriptions added from "
      "MODELS.md 9.4. The temperature table repeats 30000 m: a step, valued from above at the "
      "breakpoint itself (core/table.hpp).";
  const Axis alt{"alt_m", "m"};
  d.tables = {
      {"density", "air density", "kg/m^3", {alt}},
      {"pressure", "air pressure", "Pa", {alt}},
      {"temperature", "air temperature", "degC", {alt}},
      {"speed", "mean wind speed", "m/s", {alt}},
      {"direction",
       "mean wind direction: where the wind comes FROM, clockwise from north (-90 = from the "
       "west)",
       "deg",
       {alt}},
  };
  return d;
}

DeckSpec SpecOf(DeckKind kind) {
  return kind == DeckKind::kSlvAero ? SlvAeroSpec() : WallopsWeatherSpec();
}

// A YAML double-quoted scalar.
std::string Quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        out += c;
    }
  }
  return out + "\"";
}

// Shortest text that reads back to the same double.
std::string Num(double v) { return fmt::format("{}", v); }

// Numbers as text, separated by a space (or, with width, left-aligned in columns of it).
std::string NumberText(const std::vector<double>& v, std::size_t begin, std::size_t end,
                       std::size_t width) {
  std::string out;
  for (std::size_t i = begin; i < end; ++i) {
    if (i > begin) out += ' ';
    out += i + 1 < end ? fmt::format("{:<{}}", Num(v[i]), width) : Num(v[i]);
  }
  return out;
}

// Breakpoints and values are written as text (numbers separated by spaces; a 2-D table one
// line per x1 breakpoint), which the table reader accepts beside YAML lists: a fifth of the
// YAML nodes, and the aero deck loads in less than half the time.
void WriteTable(std::string& out, const NamedTable& t, const TableSpec& spec) {
  out += fmt::format("  - name: {}\n", t.name);
  out += fmt::format("    description: {}\n", Quoted(spec.description));
  out += fmt::format("    value_unit: {}\n", Quoted(spec.value_unit));
  out += "    axes:\n";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const auto& bp = t.breakpoints[a];
    out += fmt::format("      - name: {}\n", spec.axes[a].name);
    out += fmt::format("        unit: {}\n", Quoted(spec.axes[a].unit));
    out += fmt::format("        breakpoints: {}\n", NumberText(bp, 0, bp.size(), 0));
  }
  if (t.dimension == 1) {
    out += fmt::format("    values: {}\n", NumberText(t.values, 0, t.values.size(), 0));
    return;
  }
  // 2-D: a literal block, one line per x1 breakpoint, columns aligned.
  std::size_t width = 0;
  for (const double v : t.values) width = std::max(width, Num(v).size());
  const std::size_t n1 = t.breakpoints[0].size();
  const std::size_t n2 = t.breakpoints[1].size();
  out += fmt::format("    values: |  # one line per {} breakpoint, one column per {} breakpoint\n",
                     spec.axes[0].name, spec.axes[1].name);
  for (std::size_t i = 0; i < n1; ++i) {
    const std::string row = NumberText(t.values, i * n2, (i + 1) * n2, width);
    out += fmt::format("      {:<{}}  # {} {}\n", row, (width + 1) * n2 - 1, spec.axes[0].name,
                       Num(t.breakpoints[0][i]));
  }
}

// The spec of each of the deck's tables, in the deck's order; InputError (at the deck's file
// and the table's line) where the deck does not have exactly this kind's tables with their
// dimensions.
std::vector<const TableSpec*> SpecsOfTables(const CadacTableDeck& deck, const DeckSpec& spec) {
  std::vector<const TableSpec*> specs;
  for (const auto& t : deck.tables) {
    const auto it = std::find_if(spec.tables.begin(), spec.tables.end(),
                                 [&](const TableSpec& s) { return s.name == t.name; });
    if (it == spec.tables.end()) {
      throw core::InputError({deck.file, t.line, 0, t.name},
                             fmt::format("not a table of the {} ({} converts {})", spec.kind,
                                         spec.command, spec.known));
    }
    if (static_cast<std::size_t>(t.dimension) != it->axes.size()) {
      throw core::InputError({deck.file, t.line, 0, t.name},
                             fmt::format("is a {}DIM table, expected {}DIM in the {}", t.dimension,
                                         it->axes.size(), spec.kind));
    }
    specs.push_back(&*it);
  }
  for (const auto& s : spec.tables) {
    if (deck.Find(s.name) == nullptr) {
      throw core::InputError({deck.file, 0, 0, s.name},
                             fmt::format("missing table '{}' of the {} ({} needs all of {})",
                                         s.name, spec.kind, spec.command, spec.known));
    }
  }
  return specs;
}

}  // namespace

std::string ConvertDeckToYaml(const CadacTableDeck& deck, DeckKind kind,
                              std::string_view source_name) {
  const DeckSpec spec = SpecOf(kind);
  const std::vector<const TableSpec*> specs = SpecsOfTables(deck, spec);
  std::string out;
  out += fmt::format(
      "# rocket6 table file (scenario/table_files.hpp) generated by `{}`.\n"
      "# Do not edit by hand: regenerate it (see data/slv/README.md).\n",
      spec.command);
  out += fmt::format("format: {}\n", kTableFileFormat);
  out += "header:\n";
  out += fmt::format("  source_file: {}\n", Quoted(source_name));
  out += fmt::format("  title: {}\n", Quoted(deck.title));
  out += fmt::format("  note: {}\n", Quoted(spec.note));
  out += "tables:\n";
  for (std::size_t i = 0; i < deck.tables.size(); ++i) WriteTable(out, deck.tables[i], *specs[i]);
  return out;
}

scenario::TableSet ReadTablesOrCadacDeck(const std::string& file) {
  std::string ext = fs::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".asc") return scenario::LoadTableFile(file);
  const CadacTableDeck deck = ReadCadacTableDeck(file);
  // An AERO_DECK has the SLV's tables, a WEATHER_DECK the weather's; ConvertDeckToYaml names
  // the deck's line where one is missing or has the wrong dimension.
  const DeckKind kind = deck.Find("ca0slv3_vs_mach") || !deck.Find("density")
                            ? DeckKind::kSlvAero
                            : DeckKind::kWallopsWeather;
  return DeckTableSet(deck, kind, file);
}

scenario::TableSet DeckTableSet(const CadacTableDeck& deck, DeckKind kind,
                                const std::string& file) {
  // What ParseTableFile(ConvertDeckToYaml(...)) gives (tests DeckTables.*), without writing
  // the numbers as text and reading them back in two passes of yaml-cpp: a deck's own run,
  // which reads its aero deck and its weather deck, starts 3.8 ms (CPU) sooner.
  // ReadCadacTableDeck has checked what the table file's reader checks (finite numbers of at
  // most kMaxTableMagnitude, valid breakpoints, unique names, the values' shape), and a
  // table's line is the deck's.
  const DeckSpec spec = SpecOf(kind);
  const std::vector<const TableSpec*> specs = SpecsOfTables(deck, spec);
  std::vector<scenario::TableRecord> records;
  records.reserve(deck.tables.size());
  for (std::size_t i = 0; i < deck.tables.size(); ++i) {
    const NamedTable& t = deck.tables[i];
    const TableSpec& ts = *specs[i];
    scenario::TableRecord r;
    r.name = t.name;
    r.description = ts.description;
    r.value_unit = ts.value_unit;
    for (const Axis& a : ts.axes) r.axes.push_back({a.name, a.unit});
    const auto& bp = t.breakpoints;
    switch (t.dimension) {
      case 1:
        r.table = core::Table1D(bp[0], t.values);
        break;
      case 2:
        r.table = core::Table2D(bp[0], bp[1], t.values);
        break;
      default:
        r.table = core::Table3D(bp[0], bp[1], bp[2], t.values);
        break;
    }
    r.line = t.line;
    r.column = 1;
    records.push_back(std::move(r));
  }
  return TableSet(file, fs::path(file).filename().string(), deck.title, spec.note,
                  std::move(records));
}

std::size_t ConvertDeckFile(DeckKind kind, const std::string& deck_file,
                            const std::string& out_file) {
  config::CheckNotAnInput(out_file, {deck_file});
  const CadacTableDeck deck = ReadCadacTableDeck(deck_file);
  const std::string yaml = ConvertDeckToYaml(deck, kind, fs::path(deck_file).filename().string());
  // The output must load back as it will be loaded by the simulation, with every table.
  WriteFileAtomically(out_file, yaml, [&](const std::string& written) {
    try {
      const TableSet set = LoadTableFile(written);
      ROCKET6_CHECK(set.tables().size() == deck.tables.size());
    } catch (const core::InputError& e) {
      throw core::InternalError(fmt::format("converted file does not load back: {}", e.what()));
    }
  });
  return deck.tables.size();
}

int ConvertDeckCommand(DeckKind kind, const std::string& deck_file, const std::string& out_file) {
  const std::size_t n = ConvertDeckFile(kind, deck_file, out_file);
  fmt::print("rocket6: wrote {} ({} tables from {})\n", out_file, n, deck_file);
  return 0;
}

}  // namespace rocket6::cadac
