#include "mc/run_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <functional>
#include <stdexcept>

namespace rocket6::mc {
namespace {

using Value = std::optional<double>;

// The result columns after run, seed, status and reason, each with how a result fills it.
// A new column (e.g. navigation errors at insertion) is one more line here.
struct ResultColumn {
  const char* name;
  std::function<Value(const RunResult&)> value;
};

Value FromInsertion(const RunResult& r, double sim::Insertion::*field) {
  if (!r.insertion) return std::nullopt;
  return (*r.insertion).*field;
}

const std::vector<ResultColumn>& ResultColumns() {
  static const std::vector<ResultColumn> kColumns = {
      {"beco_time_s", [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::time_s); }},
      {"radius_error_m",
       [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::radius_error_m); }},
      {"speed_error_mps",
       [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::speed_error_mps); }},
      {"flight_path_angle_error_deg",
       [](const RunResult& r) {
         return FromInsertion(r, &sim::Insertion::flight_path_angle_error_deg);
       }},
      {"final_radius_m", [](const RunResult& r) { return r.final_radius_m; }},
      {"final_inertial_speed_mps", [](const RunResult& r) { return r.final_speed_mps; }},
      {"final_flight_path_angle_deg", [](const RunResult& r) { return r.final_fpa_deg; }},
      {"fuel_left_kg",
       [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::fuel_remaining_kg); }},
      // Navigation errors at cut-off (INS computed minus true), magnitudes.
      {"nav_position_error_m",
       [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::nav_position_error_m); }},
      {"nav_velocity_error_mps",
       [](const RunResult& r) {
         return FromInsertion(r, &sim::Insertion::nav_velocity_error_mps);
       }},
      {"nav_tilt_error_mrad",
       [](const RunResult& r) { return FromInsertion(r, &sim::Insertion::nav_tilt_error_mrad); }},
  };
  return kColumns;
}

std::string Format(const Value& v) { return v ? fmt::format("{}", *v) : std::string(); }

std::string CleanReason(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

const char* OutcomeName(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kNoBeco:
      return "no_beco";
    case RunOutcome::kFailed:
      return "failed";
    case RunOutcome::kInvalidDraw:
      return "invalid_draw";
    case RunOutcome::kError:
      return "error";
  }
  return "error";
}

std::vector<std::string> RunTableColumns(const std::vector<std::string>& dispersed_keys) {
  std::vector<std::string> c = {"run", "seed", "status", "reason"};
  for (const auto& col : ResultColumns()) c.emplace_back(col.name);
  c.insert(c.end(), dispersed_keys.begin(), dispersed_keys.end());
  return c;
}

std::string RunTableHeader(const std::vector<std::string>& dispersed_keys) {
  return fmt::format("{}", fmt::join(RunTableColumns(dispersed_keys), ","));
}

std::string RunTableRow(const RunResult& r, const std::vector<std::string>& dispersed_keys) {
  std::vector<std::string> cells = {fmt::format("{}", r.index), fmt::format("{}", r.seed),
                                    OutcomeName(r.outcome), CleanReason(r.reason)};
  for (const auto& col : ResultColumns()) cells.push_back(Format(col.value(r)));
  for (const auto& key : dispersed_keys) {
    const auto it = std::find_if(r.dispersed.begin(), r.dispersed.end(),
                                 [&](const scenario::DispersedValue& v) { return v.key == key; });
    cells.push_back(it != r.dispersed.end() ? Format(it->value) : std::string());
  }
  return fmt::format("{}", fmt::join(cells, ","));
}

int RunTable::Column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

std::optional<double> RunTable::Number(std::size_t row, int column) const {
  const std::string& s = rows.at(row).at(static_cast<std::size_t>(column));
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    throw std::runtime_error(fmt::format("runs.csv row {}, column {}: '{}' is not a number",
                                         row + 2, columns.at(column), s));
  }
  return v;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

RunTable ParseRunTable(const std::string& text) {
  RunTable t;
  std::size_t start = 0;
  bool header = true;
  while (true) {
    const auto nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    std::vector<std::string> cells = SplitCsvLine(text.substr(start, nl - start));
    if (header) {
      t.columns = std::move(cells);
      header = false;
    } else {
      t.rows.push_back(std::move(cells));
    }
    start = nl + 1;
  }
  return t;
}

}  // namespace rocket6::mc
