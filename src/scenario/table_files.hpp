#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/table.hpp"

namespace rocket6::scenario {

/// The `format` value of a rocket6 table file.
inline constexpr std::string_view kTableFileFormat = "rocket6-tables-v1";

/// Units a table file may name for an axis or for the values ("-" is dimensionless; per_deg
/// and per_rad are derivatives per degree or radian of an angle).
inline constexpr std::string_view kTableUnits[] = {
    "-",  "deg", "rad",  "per_deg", "per_rad", "m",    "s",      "kg",  "N",
    "Pa", "K",   "degC", "m/s",     "m/s^2",   "kg/s", "kg/m^3", "m^2", "kg*m^2"};

/// Largest number of breakpoints on one axis, and of values in one table, of a table file.
inline constexpr std::size_t kMaxTableFileBreakpoints = 100000;
inline constexpr std::size_t kMaxTableFileValues = 10000000;

/// Largest magnitude of a number in a table (breakpoint or value), here and in CADAC decks:
/// beyond it the differences interpolation takes overflow (1e308 - -1e308 is inf, and
/// 0 * inf is NaN), so a finite table would give NaN.
inline constexpr double kMaxTableMagnitude = 1e150;

/// Name and unit of one axis (or, for AxisSpec, the ones a caller expects).
struct AxisSpec {
  std::string_view name;  ///< e.g. "mach", "alpha_deg", "alt_m"
  std::string_view unit;  ///< one of kTableUnits, e.g. "-", "deg", "m"
};

/// One table of a table file, with its metadata.
struct TableRecord {
  struct Axis {
    std::string name;
    std::string unit;
  };
  std::string name;
  std::string description;
  std::string value_unit;  ///< one of kTableUnits
  std::vector<Axis> axes;  ///< 1, 2 or 3, in the order of the table's arguments
  std::variant<core::Table1D, core::Table2D, core::Table3D> table;  ///< by axes.size()
  int line = 0;  ///< where the table's entry starts in the file (1-based)
  int column = 0;

  int dimension() const { return static_cast<int>(axes.size()); }
};

/// The tables of one rocket6 table file, by name.
class TableSet {
 public:
  TableSet() = default;
  TableSet(std::string file, std::string source_file, std::string title, std::string note,
           std::vector<TableRecord> tables);

  const std::string& file() const { return file_; }
  const std::string& source_file() const { return source_file_; }  ///< header.source_file
  const std::string& title() const { return title_; }              ///< header.title
  const std::string& note() const { return note_; }                ///< header.note
  const std::vector<TableRecord>& tables() const { return tables_; }

  /// The table of that name, or nullptr.
  const TableRecord* Find(std::string_view name) const;

  /// The table of that name, which must exist with exactly these axes (names and units, in
  /// order) and this value unit; otherwise InputError naming the file (and the table's line)
  /// and what differs, e.g. a missing table with the closest name present.
  const core::Table1D& Require1D(std::string_view name, AxisSpec x,
                                 std::string_view value_unit) const;
  const core::Table2D& Require2D(std::string_view name, AxisSpec x1, AxisSpec x2,
                                 std::string_view value_unit) const;
  const core::Table3D& Require3D(std::string_view name, AxisSpec x1, AxisSpec x2, AxisSpec x3,
                                 std::string_view value_unit) const;

 private:
  const TableRecord& Require(std::string_view name, const std::vector<AxisSpec>& axes,
                             std::string_view value_unit) const;

  std::string file_;
  std::string source_file_;
  std::string title_;
  std::string note_;
  std::vector<TableRecord> tables_;
};

/// Reads a rocket6 table file (YAML), e.g. data/slv/aero_deck.yaml:
///
///     format: rocket6-tables-v1
///     header:
///       source_file: aero_deck_SLV.asc   # required
///       title: "..."                     # optional
///       note: "..."                      # optional
///     tables:
///       - name: cn0slv3_vs_mach_alpha    # letters, digits, underscores; unique
///         description: "..."             # optional
///         value_unit: "-"                # one of kTableUnits
///         axes:                          # 1 to 3 axes
///           - {name: mach, unit: "-", breakpoints: [0.05, 0.3, ...]}
///           - {name: alpha_deg, unit: deg, breakpoints: [0, 2, ...]}
///         values:                        # 1-D: a list; 2-D: one row per x1 breakpoint of
///           - [0, 0.0715, ...]           # n2 values; 3-D: rows of n2 lists of n3 values
///
/// Breakpoints and values may also be written as text: numbers separated by white space
/// (`breakpoints: 0.05 0.3 0.6`, `values: 0.2295 0.208 ...`), and a 2-D or 3-D table's values
/// as a literal block with one line per row of the last axis, rows in the order of the lists
/// (blank lines and '#' comments to the end of a line allowed):
///
///         values: |                      # one line per mach breakpoint
///           0      0.0715 0.1546 ...     # mach 0.05
///           0      0.0716 0.1549 ...     # mach 0.3
///
/// The same numbers either way; the text is read several times faster (a YAML node per
/// number costs yaml-cpp more than the number), which is why the converted decks use it.
///
/// Strict: every key known, every number finite, breakpoints valid (core/table.hpp), the shape
/// of the values matching the axes. Every problem throws core::InputError naming
/// file:line:column, the key and what was expected. A scenario template reads each of its table
/// files once (scenario/data_files.hpp).
TableSet LoadTableFile(const std::string& file);

/// As LoadTableFile, from text already in memory; file names the text in messages.
TableSet ParseTableFile(const std::string& text, const std::string& file);

}  // namespace rocket6::scenario
