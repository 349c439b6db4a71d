#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rocket6::cadac {

/// Largest number of breakpoints accepted on one axis of a CADAC table, and of values in one
/// table; checked before anything is allocated.
inline constexpr std::size_t kMaxCadacBreakpoints = 100000;
inline constexpr std::size_t kMaxCadacValues = 10000000;

/// One table of a CADAC deck, as written in the file (units are not part of the format).
struct NamedTable {
  std::string name;
  int dimension = 0;                             ///< 1, 2 or 3
  std::vector<std::vector<double>> breakpoints;  ///< one vector per axis (x1, x2, x3)
  /// Row-major, the CADAC layout: v(i1, i2, i3) = values[(i1 * n2 + i2) * n3 + i3].
  std::vector<double> values;
  std::string comment;  ///< the `//` comment of the NX line, trimmed (may be empty)
  int line = 0;         ///< line of the table's `1DIM/2DIM/3DIM` keyword, 1-based
};

/// A CADAC table deck (AERO_DECK, WEATHER_DECK, PROP_DECK files of CADAC++).
struct CadacTableDeck {
  std::string file;
  std::string title;  ///< rest of the TITLE line, trimmed; empty without a TITLE line
  std::vector<NamedTable> tables;

  /// The table of that name, or nullptr.
  const NamedTable* Find(std::string_view name) const;
};

/// Reads a CADAC table deck (MODELS.md 9.1), strictly:
///  - Free text may come before the first table; one optional `TITLE rest-of-line` in it.
///  - A table is a line `1DIM name` (2DIM, 3DIM), a line `NX1 n1 [NX2 n2 [NX3 n3]]` with as many
///    sizes as dimensions, then max(n1, n2, n3) rows, each on ONE line: row r holds x1[r] if
///    r < n1, x2[r] if r < n2, x3[r] if r < n3, then the n2 n3 values of row r if r < n1.
///    (The original reads a free stream of numbers; here a row may not wrap onto the next line,
///    so a missing number is reported on its own row.)
///  - `//` starts a comment to the end of any line; blank lines are ignored; nothing else may
///    stand between tables.
///  - Sizes: 1 <= n1 and 2 <= n2, n3 (a one-point x2 or x3 axis has no breakpoint in the
///    original's layout), each <= kMaxCadacBreakpoints, n1 n2 n3 <= kMaxCadacValues.
///  - Breakpoints ascending, a breakpoint repeated at most once (a step; core/table.hpp).
///  - Numbers are finite decimals; table names are unique identifiers.
///  - The word DIM may appear only in the table keywords: the original reader counts every
///    word containing it (even in free text or a comment) as a table.
/// Every violation, and unreadable, binary or truncated files, throw core::InputError naming
/// file:line:column, the table and what was expected.
CadacTableDeck ReadCadacTableDeck(const std::string& file);

/// As ReadCadacTableDeck, from text already in memory; file names the text in messages.
CadacTableDeck ParseCadacTableDeck(std::string_view text, const std::string& file);

}  // namespace rocket6::cadac
