#include "config/csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "config/text_file.hpp"
#include "core/error.hpp"

namespace rocket6::config {
namespace {

// A wind profile is a few kilobytes; anything beyond this is not one.
constexpr std::uintmax_t kMaxCsvBytes = 64u << 20;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::size_t NumericCsv::Column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  const std::string have = fmt::format("{}", fmt::join(columns, ", "));
  throw core::InputError({file, 1, 0, ""},
                         fmt::format("missing column '{}' (columns present: {})", name, have));
}

std::vector<double> NumericCsv::Values(const std::string& name) const {
  const std::size_t c = Column(name);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

NumericCsv ReadNumericCsv(const std::string& file) {
  return ParseNumericCsv(ReadUserFile(file, "CSV file", kMaxCsvBytes), file);
}

NumericCsv ParseNumericCsv(const std::string& text, const std::string& file) {
  CheckText(text, file);
  std::istringstream in(text);
  NumericCsv csv;
  csv.file = file;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields = Split(t);
    if (csv.columns.empty()) {
      csv.columns = std::move(fields);
      continue;
    }
    if (fields.size() != csv.columns.size()) {
      throw core::InputError({file, line_no, 0, ""},
                             fmt::format("expected {} fields as in the header, found {}",
                                         csv.columns.size(), fields.size()));
    }
    std::vector<double> row;
    row.reserve(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      // Plain decimal numbers only (from_chars: no hexadecimal, no leading blanks).
      std::string_view f = fields[i];
      if (f.size() > 1 && f[0] == '+' && f[1] != '-' && f[1] != '+') f.remove_prefix(1);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v)) {
        throw core::InputError({file, line_no, 0, csv.columns[i]},
                               fmt::format("expected a finite number, got '{}'", fields[i]));
      }
      row.push_back(v);
    }
    csv.rows.push_back(std::move(row));
    csv.row_lines.push_back(line_no);
  }
  if (csv.columns.empty()) throw core::InputError({file, 0, 0, ""}, "empty file (no header row)");
  if (csv.rows.empty()) throw core::InputError({file, 0, 0, ""}, "no data rows after the header");
  return csv;
}

}  // namespace rocket6::config
