#pragma once

#include <string>
#include <vector>

namespace rocket6::config {

/// A numeric table read from a CSV file: one header row of column names, then rows of numbers.
struct NumericCsv {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_lines;  ///< line of each row in the file (1-based)

  /// Index of a column by name; throws InputError naming the file and the columns it has.
  std::size_t Column(const std::string& name) const;
  std::vector<double> Values(const std::string& name) const;
};

/// Reads a CSV of numbers. Blank lines and lines starting with '#' are skipped. Every problem
/// (missing file, wrong field count, a field that is not a finite number) is an InputError
/// with the file and line.
NumericCsv ReadNumericCsv(const std::string& file);

/// As ReadNumericCsv, from text already in memory; file names the text in messages.
NumericCsv ParseNumericCsv(const std::string& text, const std::string& file);

}  // namespace rocket6::config
