#include "cadac/cadac_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "core/table.hpp"
#include "scenario/table_files.hpp"

namespace rocket6::cadac {
using config::CheckText;
using config::ReadUserFile;
using scenario::kMaxTableMagnitude;
namespace {

// A table deck is a few kilobytes; anything beyond this is not one.
constexpr std::uintmax_t kMaxDeckBytes = 64u << 20;

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

// One line of the deck, split at "//" into content (tokens) and comment.
struct Line {
  int number = 0;  // 1-based
  std::string_view comment;
  std::vector<Token> tokens;
};

std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// A token for a message: quoted, and shortened when it is long (garbage can be).
std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  if (s.size() <= kMax) return fmt::format("'{}'", s);
  return fmt::format("'{}...'", s.substr(0, kMax));
}

bool IsTableKeyword(std::string_view t) { return t == "1DIM" || t == "2DIM" || t == "3DIM"; }
bool ContainsDim(std::string_view t) { return t.find("DIM") != std::string_view::npos; }

bool IsNumberStart(std::string_view t) {
  return !t.empty() && (std::isdigit(static_cast<unsigned char>(t[0])) || t[0] == '-' ||
                        t[0] == '+' || t[0] == '.');
}

bool IsIdentifier(std::string_view t) {
  if (t.empty() || std::isdigit(static_cast<unsigned char>(t[0]))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// Reads the deck line by line and throws InputError located in it.
class DeckLines {
 public:
  DeckLines(std::string_view text, const std::string& file) : text_(text), file_(file) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);  // UTF-8 byte order mark
  }

  // The next line that has content (blank and comment-only lines are skipped), or nullptr at
  // the end of the file. The pointer is valid until the next call.
  const Line* Next() {
    while (pos_ < text_.size()) {
      const auto nl = text_.find('\n', pos_);
      std::string_view raw = text_.substr(pos_, nl == std::string_view::npos ? nl : nl - pos_);
      pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
      ++line_no_;
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      Split(raw);
      if (!line_.tokens.empty()) return &line_;
    }
    return nullptr;
  }

  // Number of the last line read (the last line of the file once Next() returned nullptr).
  int line_number() const { return line_no_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void Fail(int line, int column, const std::string& key,
                         const std::string& message) const {
    throw core::InputError({file_, line, column, key}, message);
  }

 private:
  void Split(std::string_view raw) {
    line_.number = line_no_;
    line_.tokens.clear();
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(raw[i]);
      if (c == 0) {
        Fail(line_no_, static_cast<int>(i) + 1, "", "not a text file (contains a NUL byte)");
      }
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        Fail(line_no_, static_cast<int>(i) + 1, "",
             fmt::format("not a text file (control character 0x{:02x})", c));
      }
    }
    const auto slash = raw.find("//");
    const std::string_view content = raw.substr(0, slash);
    line_.comment = slash == std::string_view::npos ? std::string_view{} : raw.substr(slash + 2);
    std::size_t i = 0;
    while (i < content.size()) {
      if (content[i] == ' ' || content[i] == '\t') {
        ++i;
        continue;
      }
      const std::size_t start = i;
      while (i < content.size() && content[i] != ' ' && content[i] != '\t') ++i;
      line_.tokens.push_back(Token{content.substr(start, i - start), static_cast<int>(start) + 1});
    }
    // The original counts every word containing DIM as a table, even in text and comments.
    const std::size_t allowed =
        !line_.tokens.empty() && ContainsDim(line_.tokens.front().text) ? 1 : 0;
    std::size_t found = 0;
    for (auto at = raw.find("DIM"); at != std::string_view::npos; at = raw.find("DIM", at + 3)) {
      if (++found > allowed) {
        Fail(line_no_, static_cast<int>(at) + 1, "",
             "the word DIM may appear only in a table keyword at the start of a line (1DIM, "
             "2DIM, 3DIM): the CADAC reader counts every word containing DIM, even in text or "
             "comments, as a table");
      }
    }
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  Line line_;
};

double ParseNumber(const DeckLines& in, const Line& line, const Token& tok, const std::string& key,
                   const std::string& what) {
  std::string_view s = tok.text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) {
    in.Fail(line.number, tok.column, key,
            fmt::format("number {} is out of range for a double ({})", Quote(tok.text), what));
  }
  if (ec != std::errc() || end != s.data() + s.size()) {
    in.Fail(line.number, tok.column, key,
            fmt::format("expected a number ({}), got {}", what, Quote(tok.text)));
  }
  if (!std::isfinite(v)) {
    in.Fail(line.number, tok.column, key,
            fmt::format("expected a finite number ({}), got {}", what, Quote(tok.text)));
  }
  if (std::abs(v) > kMaxTableMagnitude) {
    in.Fail(line.number, tok.column, key,
            fmt::format("number {} is too large for a table ({}): at most {:g} in magnitude",
                        Quote(tok.text), what, kMaxTableMagnitude));
  }
  return v;
}

std::size_t ParseSize(const DeckLines& in, const Line& line, const Token& kw, const Token& tok,
                      const std::string& key, int axis, int dimension) {
  const std::string_view s = tok.text;
  const bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
  if (!digits) {
    in.Fail(
        line.number, tok.column, key,
        fmt::format("expected a whole number of breakpoints after {}, got {}", kw.text, Quote(s)));
  }
  unsigned long long n = 0;
  const std::from_chars_result parsed = std::from_chars(s.data(), s.data() + s.size(), n);
  if (parsed.ec != std::errc() || n > kMaxCadacBreakpoints) {
    in.Fail(line.number, tok.column, key,
            fmt::format("{} {} is too large: at most {} breakpoints per axis", kw.text, Quote(s),
                        kMaxCadacBreakpoints));
  }
  const std::size_t least = axis == 0 ? 1 : 2;
  if (n < least) {
    in.Fail(line.number, tok.column, key,
            axis == 0 ? fmt::format("{} {}: a table needs at least 1 breakpoint", kw.text, n)
                      : fmt::format("{} {}: a {}DIM table needs at least 2 breakpoints on each "
                                    "axis after the first (use a table of fewer dimensions)",
                                    kw.text, n, dimension));
  }
  return static_cast<std::size_t>(n);
}

// "x1 breakpoint, x2 breakpoint and 11 values"
std::string DescribeRow(bool x1, bool x2, bool x3, std::size_t values) {
  std::vector<std::string> parts;
  if (x1) parts.push_back("x1 breakpoint");
  if (x2) parts.push_back("x2 breakpoint");
  if (x3) parts.push_back("x3 breakpoint");
  if (values > 0) parts.push_back(fmt::format("{} value{}", values, values == 1 ? "" : "s"));
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += i + 1 == parts.size() ? " and " : ", ";
    out += parts[i];
  }
  return out;
}

struct Where {
  int line = 0;
  int column = 0;
};

NamedTable ParseTable(DeckLines& in, const Line& header, const std::vector<NamedTable>& previous) {
  NamedTable t;
  t.line = header.number;
  t.dimension = header.tokens[0].text[0] - '0';
  const std::string kw(header.tokens[0].text);
  if (header.tokens.size() < 2) {
    in.Fail(header.number, header.tokens[0].column, "",
            fmt::format("expected a table name after {}", kw));
  }
  const Token& name_tok = header.tokens[1];
  if (!IsIdentifier(name_tok.text)) {
    in.Fail(header.number, name_tok.column, "",
            fmt::format("table name {} must be letters, digits and underscores, not starting "
                        "with a digit",
                        Quote(name_tok.text)));
  }
  t.name = std::string(name_tok.text);
  if (header.tokens.size() > 2) {
    in.Fail(header.number, header.tokens[2].column, t.name,
            fmt::format("unexpected {} after the table name (comments start with //)",
                        Quote(header.tokens[2].text)));
  }
  for (const auto& p : previous) {
    if (p.name == t.name) {
      in.Fail(header.number, name_tok.column, t.name,
              fmt::format("duplicate table name (first defined at line {})", p.line));
    }
  }

  // Size line.
  static constexpr const char* kSizeForms[] = {"", "NX1 n1", "NX1 n1 NX2 n2",
                                               "NX1 n1 NX2 n2 NX3 n3"};
  const int dim = t.dimension;
  const Line* nx = in.Next();
  if (nx == nullptr) {
    in.Fail(
        in.line_number(), 0, t.name,
        fmt::format("file ends before the size line '{}' of this {} table", kSizeForms[dim], kw));
  }
  const int nx_line = nx->number;
  std::size_t n[3] = {1, 1, 1};
  for (int a = 0; a < dim; ++a) {
    const std::string want = fmt::format("NX{}", a + 1);
    const std::size_t k = 2 * static_cast<std::size_t>(a);
    if (k >= nx->tokens.size()) {
      in.Fail(nx_line, 0, t.name,
              fmt::format("a {} table needs the size line '{}': {} is missing", kw, kSizeForms[dim],
                          want));
    }
    const Token& key_tok = nx->tokens[k];
    if (key_tok.text != want) {
      in.Fail(nx_line, key_tok.column, t.name,
              fmt::format("expected {} (the size line of a {} table is '{}'), got {}", want, kw,
                          kSizeForms[dim], Quote(key_tok.text)));
    }
    if (k + 1 >= nx->tokens.size()) {
      in.Fail(nx_line, key_tok.column, t.name,
              fmt::format("expected the number of breakpoints after {}", want));
    }
    n[a] = ParseSize(in, *nx, key_tok, nx->tokens[k + 1], t.name, a, dim);
  }
  if (nx->tokens.size() > 2 * static_cast<std::size_t>(dim)) {
    const Token& extra = nx->tokens[2 * static_cast<std::size_t>(dim)];
    in.Fail(nx_line, extra.column, t.name,
            fmt::format("unexpected {} after the sizes of a {} table '{}' (comments start with "
                        "//)",
                        Quote(extra.text), kw, kSizeForms[dim]));
  }
  if (n[0] * n[1] * n[2] > kMaxCadacValues) {
    in.Fail(nx_line, nx->tokens[0].column, t.name,
            fmt::format("{} x {} x {} values are too many: at most {} per table", n[0], n[1], n[2],
                        kMaxCadacValues));
  }
  t.comment = std::string(Trim(nx->comment));
  const std::string sizes_text = [&] {
    std::string s;
    for (int a = 0; a < dim; ++a) s += fmt::format("{}NX{} {}", a ? " " : "", a + 1, n[a]);
    return s;
  }();

  // Rows.
  const std::size_t per_row = n[1] * n[2];
  const std::size_t rows = std::max({n[0], n[1], n[2]});
  t.breakpoints.resize(static_cast<std::size_t>(dim));
  std::vector<std::vector<Where>> where(static_cast<std::size_t>(dim));
  for (int a = 0; a < dim; ++a) {
    t.breakpoints[a].reserve(n[a]);
    where[a].reserve(n[a]);
  }
  t.values.reserve(n[0] * per_row);
  for (std::size_t r = 0; r < rows; ++r) {
    const bool has[3] = {r < n[0], dim >= 2 && r < n[1], dim >= 3 && r < n[2]};
    const std::size_t n_values = has[0] ? per_row : 0;
    const std::size_t expected = has[0] + has[1] + has[2] + n_values;
    const std::string content = DescribeRow(has[0], has[1], has[2], n_values);
    const Line* row = in.Next();
    if (row == nullptr) {
      in.Fail(in.line_number(), 0, t.name,
              fmt::format("file ends after {} of the {} rows this table declares ({}); expected "
                          "row {}: {}",
                          r, rows, sizes_text, r + 1, content));
    }
    if (ContainsDim(row->tokens[0].text)) {
      in.Fail(row->number, row->tokens[0].column, t.name,
              fmt::format("the table has only {} of the {} rows it declares ({}); expected row "
                          "{}: {}",
                          r, rows, sizes_text, r + 1, content));
    }
    if (row->tokens.size() != expected) {
      const int col = row->tokens.size() > expected ? row->tokens[expected].column : 0;
      in.Fail(row->number, col, t.name,
              fmt::format("row {} of {}: expected {} number{} ({}), found {}", r + 1, rows,
                          expected, expected == 1 ? "" : "s", content, row->tokens.size()));
    }
    std::size_t k = 0;
    for (int a = 0; a < dim; ++a) {
      if (!has[a]) continue;
      const Token& tok = row->tokens[k++];
      t.breakpoints[a].push_back(
          ParseNumber(in, *row, tok, t.name, fmt::format("x{} breakpoint {}", a + 1, r + 1)));
      where[a].push_back(Where{row->number, tok.column});
    }
    for (std::size_t v = 0; v < n_values; ++v) {
      t.values.push_back(ParseNumber(in, *row, row->tokens[k++], t.name,
                                     fmt::format("value {} of row {}", v + 1, r + 1)));
    }
  }
  for (int a = 0; a < dim; ++a) {
    if (const auto problem = core::FindBreakpointProblem(t.breakpoints[a])) {
      const Where& w = where[a][problem->index];
      in.Fail(w.line, w.column, t.name, fmt::format("x{}: {}", a + 1, problem->message));
    }
  }
  return t;
}

}  // namespace

const NamedTable* CadacTableDeck::Find(std::string_view name) const {
  for (const auto& t : tables) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

CadacTableDeck ParseCadacTableDeck(std::string_view text, const std::string& file) {
  if (text.size() > kMaxDeckBytes) {
    throw core::InputError({file, 0, 0, ""},
                           fmt::format("file too large for a table deck ({} bytes)", text.size()));
  }
  CheckText(text, file);
  CadacTableDeck deck;
  deck.file = file;
  DeckLines in(text, file);
  int title_line = 0;

  // Free text and TITLE, up to the first table keyword.
  const Line* line = in.Next();
  while (line != nullptr && !ContainsDim(line->tokens[0].text)) {
    if (line->tokens[0].text == "TITLE") {
      if (title_line > 0) {
        in.Fail(line->number, line->tokens[0].column, "TITLE",
                fmt::format("second TITLE line (the first is line {})", title_line));
      }
      if (line->tokens.size() < 2) {
        in.Fail(line->number, line->tokens[0].column, "TITLE", "TITLE without a title");
      }
      // The title is the rest of the line as written, between its first and last word.
      const Token& first = line->tokens[1];
      const Token& last = line->tokens.back();
      const char* begin = first.text.data();
      const char* end = last.text.data() + last.text.size();
      deck.title = std::string(begin, end);
      title_line = line->number;
    }
    line = in.Next();
  }
  if (line == nullptr) {
    in.Fail(in.line_number(), 0, "",
            "no tables found: expected a line '1DIM name', '2DIM name' or '3DIM name'");
  }

  // Tables, one after the other, to the end of the file.
  while (line != nullptr) {
    const Token& first = line->tokens[0];
    if (!ContainsDim(first.text)) {
      const std::string& prev = deck.tables.back().name;
      if (IsNumberStart(first.text)) {
        in.Fail(line->number, first.column, prev,
                "more rows than the table's size line declares (or a row wrapped onto a second "
                "line: each row must be on one line)");
      }
      in.Fail(line->number, first.column, prev,
              fmt::format("expected the next table ('1DIM name', '2DIM name' or '3DIM name') or "
                          "the end of the file, got {}; text between tables is not allowed",
                          Quote(first.text)));
    }
    if (!IsTableKeyword(first.text)) {
      in.Fail(
          line->number, first.column, "",
          fmt::format("unknown table keyword {}: expected 1DIM, 2DIM or 3DIM", Quote(first.text)));
    }
    deck.tables.push_back(ParseTable(in, *line, deck.tables));
    line = in.Next();
  }
  return deck;
}

CadacTableDeck ReadCadacTableDeck(const std::string& file) {
  return ParseCadacTableDeck(ReadUserFile(file, "CADAC table deck", kMaxDeckBytes), file);
}

}  // namespace rocket6::cadac
