// runs.csv: one row per Monte Carlo run, the result columns and the drawn dispersed values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "output/run_record.hpp"

namespace rocket6::mc {

/// The runs.csv columns: run, seed, status, reason, envelope_exceeded (the exceeded limits'
/// names joined by ';'), the result columns (output::kResultFields
/// with a runs.csv column), then one column per
/// dispersed key path, in the order given.
std::vector<std::string> RunTableColumns(const std::vector<std::string>& dispersed_keys);
/// The header line (no newline).
std::string RunTableHeader(const std::vector<std::string>& dispersed_keys);
/// The one function that builds a row (no newline): the columns of RunTableColumns. Doubles
/// in their shortest round-trip form ({fmt} "{}"), so a row read back gives the same bits;
/// absent values are empty; the reason has its commas and line breaks replaced by ';' and ' '.
std::string RunTableRow(const output::RunRecord& r, const std::vector<std::string>& dispersed_keys);

/// A runs.csv read back.
struct RunTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  /// Index of a column, or -1.
  int Column(const std::string& name) const;
  /// The value of a numeric cell; empty for an empty cell. Throws std::runtime_error for text.
  std::optional<double> Number(std::size_t row, int column) const;
};

/// Splits one line at commas (runs.csv has no quoted fields).
std::vector<std::string> SplitCsvLine(const std::string& line);
/// Parses complete lines (each ending in '\n'); a last line without its newline is ignored.
RunTable ParseRunTable(const std::string& text);

}  // namespace rocket6::mc
