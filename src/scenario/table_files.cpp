#include "scenario/table_files.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string_view>
#include <variant>

#include "config/text_file.hpp"
#include "config/yaml_reader.hpp"
#include "core/error.hpp"

namespace rocket6::scenario {
using config::EditDistance;
using config::KindName;
using config::ParseYamlText;
using config::QuoteForMessage;
using config::ReadUserFile;
using config::ShortenForMessage;
namespace {

constexpr std::uintmax_t kMaxTableFileBytes = 64u << 20;

bool IsIdentifier(std::string_view t) {
  if (t.empty() || std::isdigit(static_cast<unsigned char>(t[0]))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool IsKnownUnit(std::string_view u) {
  return std::find(std::begin(kTableUnits), std::end(kTableUnits), u) != std::end(kTableUnits);
}

// Errors located at YAML nodes of one file, and inside the text of a scalar.
class Locator {
 public:
  Locator(const std::string& file, const std::string& text) : file_(file), text_(text) {}
  const std::string& file() const { return file_; }

  // Where character `offset` of `content_line`, line `line_index` of scalar n's value, is in
  // the file. Exact for a literal block (|: the value's lines are the file's lines after the
  // indicator, less their indentation) and for a value on one line; elsewhere (a folded or
  // a plain multi-line value) the node's own place.
  core::InputLocation InScalar(const YAML::Node& n, std::size_t line_index,
                               std::string_view content_line, std::size_t offset,
                               const std::string& key) const {
    core::InputLocation loc = At(n, key);
    const YAML::Mark m = n.Mark();
    if (m.pos < 0 || static_cast<std::size_t>(m.pos) >= text_.size()) return loc;
    const char first = text_[m.pos];
    if (first == '|') {
      // The start of file line m.line + 1 + line_index.
      std::size_t at = static_cast<std::size_t>(m.pos);
      for (std::size_t k = 0; k <= line_index; ++k) {
        at = text_.find('\n', at);
        if (at == std::string::npos) return loc;
        ++at;
      }
      std::size_t end = text_.find('\n', at);
      if (end == std::string::npos) end = text_.size();
      std::string_view file_line(text_.data() + at, end - at);
      if (!file_line.empty() && file_line.back() == '\r') file_line.remove_suffix(1);
      if (file_line.size() < content_line.size() ||
          file_line.substr(file_line.size() - content_line.size()) != content_line) {
        return loc;
      }
      loc.line = m.line + 2 + static_cast<int>(line_index);
      loc.column = static_cast<int>(file_line.size() - content_line.size() + offset) + 1;
    } else if (first != '>' && line_index == 0 && n.Scalar().find('\n') == std::string::npos) {
      const int quote = first == '"' || first == '\'' ? 1 : 0;
      loc.column = m.column + 1 + quote + static_cast<int>(offset);
    }
    return loc;
  }

  core::InputLocation At(const YAML::Node& node, const std::string& key) const {
    core::InputLocation loc{file_, 0, 0, key};
    if (node.IsDefined() && node.Mark().line >= 0) {
      loc.line = node.Mark().line + 1;
      loc.column = node.Mark().column + 1;
    }
    return loc;
  }
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    throw core::InputError(At(node, key), message);
  }

 private:
  const std::string& file_;
  const std::string& text_;
};

// The keys of one YAML mapping, checked against the keys it may have.
class Fields {
 public:
  Fields(const Locator& loc, const YAML::Node& node, std::string path,
         std::vector<std::string_view> known)
      : loc_(loc), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) {
      loc.Fail(node, path_, fmt::format("expected a mapping, got {}", KindName(node)));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) loc.Fail(it->first, path_, "keys must be plain names");
      const std::string key = it->first.Scalar();
      for (const auto& [k, v] : entries_) {
        if (k == key) loc.Fail(it->first, Child(key), "duplicate key (each key may appear once)");
      }
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string best;
        int best_d = 1 << 30;
        for (const auto k : known) {
          const int d = EditDistance(key, std::string(k));
          if (d < best_d) {
            best_d = d;
            best = std::string(k);
          }
        }
        std::string msg = fmt::format("unknown key '{}'", key);
        if (best_d <= std::max<int>(2, static_cast<int>(key.size()) / 3)) {
          msg += fmt::format(" (did you mean '{}'?)", best);
        }
        msg += fmt::format("; known keys here: {}", fmt::join(known, ", "));
        loc.Fail(it->first, Child(key), msg);
      }
      entries_.emplace_back(key, it->second);
    }
  }

  std::string Child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const YAML::Node& node() const { return node_; }

  // The value of key, or an undefined node when absent.
  YAML::Node Optional(const std::string& key) const {
    for (const auto& [k, v] : entries_) {
      if (k == key) return v;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }
  YAML::Node Required(const std::string& key, const std::string& expected) const {
    YAML::Node v = Optional(key);
    if (!v.IsDefined()) {
      loc_.Fail(node_, Child(key), fmt::format("missing required key '{}' ({})", key, expected));
    }
    return v;
  }
  std::string Text(const std::string& key, bool required) const {
    const YAML::Node v = required ? Required(key, "expected text") : Optional(key);
    if (!v.IsDefined()) return "";
    if (!v.IsScalar()) {
      loc_.Fail(v, Child(key), fmt::format("expected text, got {}", KindName(v)));
    }
    return v.Scalar();
  }

 private:
  const Locator& loc_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

// A number of a table, or a message saying why the text is none.
std::variant<double, std::string> ParseTableNumber(std::string_view text) {
  std::string_view s = text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v)) {
    return fmt::format("expected a finite number, got {}", QuoteForMessage(std::string(text)));
  }
  if (std::abs(v) > kMaxTableMagnitude) {
    return fmt::format("{} is too large for a table: at most {:g} in magnitude",
                       ShortenForMessage(std::string(text)), kMaxTableMagnitude);
  }
  return v;
}

double Number(const Locator& loc, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) {
    loc.Fail(n, key, fmt::format("expected a number, got {}", KindName(n)));
  }
  auto v = ParseTableNumber(n.Scalar());
  if (const auto* message = std::get_if<std::string>(&v)) loc.Fail(n, key, *message);
  return std::get<double>(v);
}

// Numbers written as text: separated by white space, one row per line, '#' to the end of a
// line a comment. Each number keeps its place in the scalar's value (line, offset), from which
// a message finds it in the file.
struct TextPos {
  std::uint32_t line = 0, offset = 0;
};
struct TextRow {
  std::vector<double> values;
  std::vector<TextPos> at;  ///< of each value
};

// Line `index` of a scalar's value.
std::string_view LineOf(const std::string& text, std::size_t index) {
  std::size_t start = 0;
  for (std::size_t k = 0; k < index && start <= text.size(); ++k) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) return {};
    start = end + 1;
  }
  if (start > text.size()) return {};
  const std::size_t end = std::min(text.find('\n', start), text.size());
  return std::string_view(text).substr(start, end - start);
}

core::InputLocation Where(const Locator& loc, const YAML::Node& n, const std::string& key,
                          TextPos p) {
  return loc.InScalar(n, p.line, LineOf(n.Scalar(), p.line), p.offset, key);
}

std::vector<TextRow> TextRows(const Locator& loc, const YAML::Node& n, const std::string& key) {
  std::vector<TextRow> rows;
  const std::string& text = n.Scalar();
  std::size_t total = 0;
  std::size_t line_start = 0;
  for (std::uint32_t line_index = 0; line_start <= text.size(); ++line_index) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    const std::string_view line(text.data() + line_start, line_end - line_start);
    const std::string_view numbers = line.substr(0, line.find('#'));
    TextRow row;
    std::size_t i = 0;
    while (true) {
      while (i < numbers.size() && std::isspace(static_cast<unsigned char>(numbers[i]))) ++i;
      if (i == numbers.size()) break;
      std::size_t j = i;
      while (j < numbers.size() && !std::isspace(static_cast<unsigned char>(numbers[j]))) ++j;
      const TextPos at{line_index, static_cast<std::uint32_t>(i)};
      auto v = ParseTableNumber(numbers.substr(i, j - i));
      if (const auto* message = std::get_if<std::string>(&v)) {
        throw core::InputError(loc.InScalar(n, line_index, line, i, key), *message);
      }
      if (++total > kMaxTableFileValues) {
        throw core::InputError(loc.InScalar(n, line_index, line, i, key),
                               fmt::format("more than {} numbers", kMaxTableFileValues));
      }
      row.values.push_back(std::get<double>(v));
      row.at.push_back(at);
      i = j;
    }
    if (!row.values.empty()) rows.push_back(std::move(row));
    line_start = line_end + 1;
  }
  return rows;
}

// The rows of a text run together.
TextRow Joined(std::vector<TextRow> rows) {
  TextRow all;
  for (auto& r : rows) {
    all.values.insert(all.values.end(), r.values.begin(), r.values.end());
    all.at.insert(all.at.end(), r.at.begin(), r.at.end());
  }
  return all;
}

std::string Unit(const Locator& loc, const Fields& f, const std::string& key) {
  const std::string u = f.Text(key, true);
  if (!IsKnownUnit(u)) {
    loc.Fail(f.Optional(key), f.Child(key),
             fmt::format("unknown unit '{}'; known units: {}", u, fmt::join(kTableUnits, ", ")));
  }
  return u;
}

// Exactly `expected` numbers (0: any count from 1 to kMaxTableFileBreakpoints), as a list or
// as text; for text, with the place of each (a list's items have their own nodes).
struct NumberList {
  std::vector<double> values;
  std::vector<TextPos> at;
};

// Where number i of a list or text n is, for a message about it.
core::InputLocation WhereNumber(const Locator& loc, const YAML::Node& n, const std::string& key,
                                const NumberList& list, std::size_t i) {
  if (n.IsScalar()) return Where(loc, n, key, list.at[i]);
  return loc.At(n[i], fmt::format("{}[{}]", key, i));
}

NumberList Numbers(const Locator& loc, const YAML::Node& n, const std::string& key,
                   std::size_t expected, const std::string& why) {
  NumberList out;
  if (n.IsScalar()) {
    TextRow all = Joined(TextRows(loc, n, key));
    out.values = std::move(all.values);
    out.at = std::move(all.at);
  } else if (n.IsSequence()) {
    out.values.reserve(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.values.push_back(Number(loc, n[i], fmt::format("{}[{}]", key, i)));
    }
  } else {
    loc.Fail(n, key,
             fmt::format("expected a list of numbers{} (or the numbers as text), got {}", why,
                         KindName(n)));
  }
  const std::size_t got = out.values.size();
  if (expected == 0 && (got == 0 || got > kMaxTableFileBreakpoints)) {
    loc.Fail(n, key,
             fmt::format("expected 1 to {} numbers, got {}", kMaxTableFileBreakpoints, got));
  }
  if (expected != 0 && got != expected) {
    loc.Fail(n, key, fmt::format("expected {} numbers{}, got {}", expected, why, got));
  }
  return out;
}

// Values of a table with these axes, nested one list level per axis, appended row-major.
void ReadValues(const Locator& loc, const YAML::Node& n, const std::string& key,
                const std::vector<TableRecord::Axis>& axes,
                const std::vector<std::vector<double>>& bp, std::size_t level,
                std::vector<double>& out) {
  const std::size_t count = bp[level].size();
  const std::string why = fmt::format(", one per {} breakpoint", axes[level].name);
  if (level + 1 == axes.size()) {
    const NumberList row = Numbers(loc, n, key, count, why);
    out.insert(out.end(), row.values.begin(), row.values.end());
    return;
  }
  if (!n.IsSequence() || n.size() != count) {
    const std::string got =
        n.IsSequence() ? fmt::format("a list of {}", n.size()) : std::string(KindName(n));
    loc.Fail(n, key, fmt::format("expected a list of {} rows{}, got {}", count, why, got));
  }
  for (std::size_t i = 0; i < count; ++i) {
    ReadValues(loc, n[i], fmt::format("{}[{}]", key, i), axes, bp, level + 1, out);
  }
}

// Values of a 2-D or 3-D table written as text: one row (a value per breakpoint of the last
// axis) per line, the rows in row-major order of the other axes.
void ReadValueRows(const Locator& loc, const YAML::Node& n, const std::string& key,
                   const std::vector<TableRecord::Axis>& axes,
                   const std::vector<std::vector<double>>& bp, std::vector<double>& out) {
  const std::vector<TextRow> rows = TextRows(loc, n, key);
  const std::size_t per_row = bp.back().size();
  std::size_t row_count = 1;
  std::vector<std::string> per;
  for (std::size_t a = 0; a + 1 < bp.size(); ++a) {
    row_count *= bp[a].size();
    per.push_back(axes[a].name);
  }
  // YAML runs the lines of a plain or folded (>) scalar together: one line where several are
  // due is most likely that.
  const char* hint =
      rows.size() == 1 && row_count > 1 ? " (lines of values need a literal block: values: |)" : "";
  for (const TextRow& r : rows) {
    if (r.values.size() != per_row) {
      throw core::InputError(Where(loc, n, key, r.at.front()),
                             fmt::format("expected {} numbers in each line, one per {} breakpoint, "
                                         "got {}{}",
                                         per_row, axes.back().name, r.values.size(), hint));
    }
  }
  if (rows.size() != row_count) {
    loc.Fail(
        n, key,
        fmt::format("expected {} lines of values, one per {} breakpoint{}, got {}{}", row_count,
                    fmt::join(per, " and "), per.size() > 1 ? " pair" : "", rows.size(), hint));
  }
  for (const TextRow& r : rows) out.insert(out.end(), r.values.begin(), r.values.end());
}

TableRecord ReadTable(const Locator& loc, const YAML::Node& node, std::size_t index,
                      const std::vector<TableRecord>& previous) {
  Fields f(loc, node, fmt::format("tables[{}]", index),
           {"name", "description", "value_unit", "axes", "values"});
  TableRecord t;
  t.line = loc.At(node, "").line;
  t.column = loc.At(node, "").column;
  t.name = f.Text("name", true);
  if (!IsIdentifier(t.name)) {
    loc.Fail(f.Optional("name"), f.Child("name"),
             fmt::format("table name '{}' must be letters, digits and underscores, not starting "
                         "with a digit",
                         t.name));
  }
  for (const auto& p : previous) {
    if (p.name == t.name) {
      loc.Fail(f.Optional("name"), f.Child("name"),
               fmt::format("duplicate table '{}' (first at line {})", t.name, p.line));
    }
  }
  const std::string path = "tables." + t.name;
  const Fields g(loc, node, path, {"name", "description", "value_unit", "axes", "values"});
  t.description = g.Text("description", false);
  t.value_unit = Unit(loc, g, "value_unit");

  const YAML::Node axes = g.Required("axes", "a list of 1 to 3 axes");
  if (!axes.IsSequence() || axes.size() < 1 || axes.size() > 3) {
    const std::string got =
        axes.IsSequence() ? fmt::format("a list of {}", axes.size()) : KindName(axes);
    loc.Fail(axes, g.Child("axes"), fmt::format("expected a list of 1 to 3 axes, got {}", got));
  }
  std::vector<std::vector<double>> bp;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string axis_path = fmt::format("{}.axes[{}]", path, a);
    const Fields af(loc, axes[a], axis_path, {"name", "unit", "breakpoints"});
    TableRecord::Axis axis;
    axis.name = af.Text("name", true);
    if (!IsIdentifier(axis.name)) {
      loc.Fail(af.Optional("name"), af.Child("name"),
               fmt::format("axis name '{}' must be letters, digits and underscores", axis.name));
    }
    axis.unit = Unit(loc, af, "unit");
    const YAML::Node bn = af.Required("breakpoints", "a list of ascending numbers");
    NumberList list = Numbers(loc, bn, af.Child("breakpoints"), 0, "");
    if (const auto problem = core::FindBreakpointProblem(list.values)) {
      throw core::InputError(WhereNumber(loc, bn, af.Child("breakpoints"), list, problem->index),
                             problem->message);
    }
    bp.push_back(std::move(list.values));
    t.axes.push_back(std::move(axis));
  }

  std::size_t total = 1;
  for (const auto& b : bp) total *= b.size();  // <= 1e15: no overflow
  if (total > kMaxTableFileValues) {
    loc.Fail(
        axes, g.Child("axes"),
        fmt::format("{} values are too many: at most {} per table", total, kMaxTableFileValues));
  }
  const YAML::Node vn = g.Required("values", "the table's values");
  std::vector<double> values;
  values.reserve(total);
  if (vn.IsScalar() && bp.size() > 1) {
    ReadValueRows(loc, vn, g.Child("values"), t.axes, bp, values);
  } else {
    ReadValues(loc, vn, g.Child("values"), t.axes, bp, 0, values);
  }

  switch (bp.size()) {
    case 1:
      t.table = core::Table1D(std::move(bp[0]), std::move(values));
      break;
    case 2:
      t.table = core::Table2D(std::move(bp[0]), std::move(bp[1]), std::move(values));
      break;
    default:
      t.table =
          core::Table3D(std::move(bp[0]), std::move(bp[1]), std::move(bp[2]), std::move(values));
      break;
  }
  return t;
}

YAML::Node ParseTableYaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxTableFileBytes) {
    throw core::InputError({file, 0, 0, ""},
                           fmt::format("file too large for a table file ({} bytes)", text.size()));
  }
  const YAML::Node root = ParseYamlText(text, file);
  if (!root.IsMap()) {
    throw core::InputError({file, 1, 1, ""},
                           fmt::format("expected a table file: a YAML mapping with format, "
                                       "header and tables, got {}",
                                       root.IsNull() ? "no content" : KindName(root)));
  }
  return root;
}

std::string DescribeAxes(const std::vector<AxisSpec>& axes) {
  std::vector<std::string> parts;
  for (const auto& a : axes) parts.push_back(fmt::format("{} [{}]", a.name, a.unit));
  return fmt::format("({})", fmt::join(parts, ", "));
}

std::string DescribeAxes(const std::vector<TableRecord::Axis>& axes) {
  std::vector<std::string> parts;
  for (const auto& a : axes) parts.push_back(fmt::format("{} [{}]", a.name, a.unit));
  return fmt::format("({})", fmt::join(parts, ", "));
}

}  // namespace

TableSet::TableSet(std::string file, std::string source_file, std::string title, std::string note,
                   std::vector<TableRecord> tables)
    : file_(std::move(file)),
      source_file_(std::move(source_file)),
      title_(std::move(title)),
      note_(std::move(note)),
      tables_(std::move(tables)) {}

const TableRecord* TableSet::Find(std::string_view name) const {
  for (const auto& t : tables_) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const TableRecord& TableSet::Require(std::string_view name, const std::vector<AxisSpec>& axes,
                                     std::string_view value_unit) const {
  const std::string key = fmt::format("tables.{}", name);
  const TableRecord* t = Find(name);
  if (t == nullptr) {
    std::string best;
    int best_d = 1 << 30;
    for (const auto& r : tables_) {
      const int d = EditDistance(std::string(name), r.name);
      if (d < best_d) {
        best_d = d;
        best = r.name;
      }
    }
    std::string msg = fmt::format("missing required table '{}'", name);
    if (!best.empty() && best_d <= std::max<int>(2, static_cast<int>(name.size()) / 3)) {
      msg += fmt::format(" (did you mean '{}'?)", best);
    }
    msg += fmt::format("; the file has {} table{}", tables_.size(), tables_.size() == 1 ? "" : "s");
    throw core::InputError({file_, 0, 0, key}, msg);
  }
  bool same = t->axes.size() == axes.size() && t->value_unit == value_unit;
  for (std::size_t i = 0; same && i < axes.size(); ++i) {
    same = t->axes[i].name == axes[i].name && t->axes[i].unit == axes[i].unit;
  }
  if (!same) {
    throw core::InputError(
        {file_, t->line, t->column, key},
        fmt::format("expected a {}-D table of values in [{}] vs {}, found a {}-D table of values "
                    "in [{}] vs {}",
                    axes.size(), value_unit, DescribeAxes(axes), t->axes.size(), t->value_unit,
                    DescribeAxes(t->axes)));
  }
  return *t;
}

const core::Table1D& TableSet::Require1D(std::string_view name, AxisSpec x,
                                         std::string_view value_unit) const {
  return std::get<core::Table1D>(Require(name, {x}, value_unit).table);
}

const core::Table2D& TableSet::Require2D(std::string_view name, AxisSpec x1, AxisSpec x2,
                                         std::string_view value_unit) const {
  return std::get<core::Table2D>(Require(name, {x1, x2}, value_unit).table);
}

const core::Table3D& TableSet::Require3D(std::string_view name, AxisSpec x1, AxisSpec x2,
                                         AxisSpec x3, std::string_view value_unit) const {
  return std::get<core::Table3D>(Require(name, {x1, x2, x3}, value_unit).table);
}

TableSet LoadTableFile(const std::string& file) {
  return ParseTableFile(ReadUserFile(file, "table file", kMaxTableFileBytes), file);
}

TableSet ParseTableFile(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseTableYaml(text, file);
  const Locator loc(file, text);
  const Fields top(loc, root, "", {"format", "header", "tables"});
  const std::string format = top.Text("format", true);
  if (format != kTableFileFormat) {
    loc.Fail(top.Optional("format"), "format",
             fmt::format("expected '{}', got '{}'", kTableFileFormat, format));
  }
  const Fields header(loc, top.Required("header", "source_file, title, note"), "header",
                      {"source_file", "title", "note"});
  std::string source_file = header.Text("source_file", true);
  std::string title = header.Text("title", false);
  std::string note = header.Text("note", false);

  const YAML::Node list = top.Required("tables", "a list of tables");
  if (!list.IsSequence() || list.size() == 0) {
    loc.Fail(list, "tables",
             fmt::format("expected a non-empty list of tables, got {}",
                         list.IsSequence() ? "an empty list" : KindName(list)));
  }
  std::vector<TableRecord> tables;
  tables.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    tables.push_back(ReadTable(loc, list[i], i, tables));
  }
  return TableSet(file, std::move(source_file), std::move(title), std::move(note),
                  std::move(tables));
}

}  // namespace rocket6::scenario
