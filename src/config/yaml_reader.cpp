#include "config/yaml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <sstream>

#include "config/text_file.hpp"

namespace rocket6::config {
namespace fs = std::filesystem;

bool Range::Contains(double v) const {
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  std::string s = Bounds();
  if (unit[0] != '\0') s += fmt::format(" ({})", unit);
  return s;
}

std::string Range::Bounds() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string s;
  if (has_lo && has_hi) {
    s = fmt::format("in {}{:g}, {:g}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  } else if (has_lo) {
    s = fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  } else if (has_hi) {
    s = fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  } else {
    s = "any finite value";
  }
  return s;
}

void MergeKeySpec(KeySpec& into, const KeySpec& other) {
  const auto widen = [](std::string& a, const std::string& b) {
    if (a == b) return;
    // Each alternative once, whatever order the readings came in.
    std::vector<std::string> parts;
    for (const std::string& text : {a, b}) {
      for (std::size_t start = 0;;) {
        const std::size_t bar = text.find(" | ", start);
        const std::string part = text.substr(start, bar - start);
        if (std::find(parts.begin(), parts.end(), part) == parts.end()) parts.push_back(part);
        if (bar == std::string::npos) break;
        start = bar + 3;
      }
    }
    a = fmt::format("{}", fmt::join(parts, " | "));
  };
  widen(into.kind, other.kind);
  widen(into.unit, other.unit);
  widen(into.default_text, other.default_text);
  widen(into.allowed, other.allowed);
}

std::string SchemaPath(const std::string& dotted) {
  std::string out;
  for (std::size_t i = 0; i < dotted.size(); ++i) {
    out += dotted[i];
    if (dotted[i] != '[') continue;
    std::size_t j = i + 1;
    while (j < dotted.size() && std::isdigit(static_cast<unsigned char>(dotted[j]))) ++j;
    if (j < dotted.size() && dotted[j] == ']') i = j - 1;  // the digits dropped
  }
  return out;
}

// No upper bound: every finite number above the lower one is accepted (a hidden bound would be
// refused under a message that does not state it).
Range Positive(const char* unit) { return Range{0.0, kUnbounded, true, false, unit}; }
Range NonNegative(const char* unit) { return Range{0.0, kUnbounded, false, false, unit}; }
Range Between(double lo, double hi, const char* unit) { return Range{lo, hi, false, false, unit}; }

core::InputLocation ReaderContext::Locate(const YAML::Node& node, const std::string& path) const {
  // The innermost overridden prefix of the path names the --set option that supplied it.
  std::string prefix = path;
  while (!prefix.empty()) {
    if (auto it = overrides.find(prefix); it != overrides.end()) {
      return core::InputLocation{it->second, 0, 0, path};
    }
    const auto dot = prefix.rfind('.');
    if (dot == std::string::npos) break;
    prefix.resize(dot);
  }
  core::InputLocation loc{file, 0, 0, path};
  const bool in_file = node.IsDefined() && node.Mark().line >= 0;
  if (in_file) {
    loc.line = node.Mark().line + 1;
    loc.column = node.Mark().column + 1;
    return loc;
  }
  // A node with no place in the file that lies on the way to an override (--set a.b=1
  // creates the mapping a) was made by that option.
  for (const auto& [overridden, option] : overrides) {
    if (overridden.compare(0, path.size(), path) == 0 &&
        (overridden.size() == path.size() || overridden[path.size()] == '.' ||
         overridden[path.size()] == '[')) {
      return core::InputLocation{option, 0, 0, path};
    }
  }
  return loc;
}

const char* KindName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "an empty value";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

namespace {

// YAML's spellings of infinity and NaN, refused as not finite like the words inf and nan.
bool IsYamlNonFinite(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF" || s == ".nan" || s == ".NaN" || s == ".NAN";
}

// Strict number parse: the whole scalar must be a decimal number (no hexadecimal, no
// surrounding text); inf and nan parse, to be refused as not finite.
bool ParseDouble(std::string_view s, double& out) {
  if (IsYamlNonFinite(s)) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::string ShortenForMessage(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::size_t cut = std::min(text.size(), kMax);
  while (cut > 0 && cut < text.size() && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) {
    --cut;  // not inside a UTF-8 sequence
  }
  std::string out;
  for (std::size_t i = 0; i < cut; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7F) {
      out += fmt::format("\\x{:02x}", c);
    } else {
      out += static_cast<char>(c);
    }
  }
  if (cut < text.size()) out += "...";
  return out;
}

std::string QuoteForMessage(std::string_view text) { return "'" + ShortenForMessage(text) + "'"; }

MapReader::MapReader(ReaderContext& ctx, const YAML::Node& node, std::string path,
                     YAML::Node effective)
    : ctx_(ctx), node_(node), path_(std::move(path)), effective_(effective) {
  if (!node_.IsDefined() || node_.IsNull()) return;  // absent mapping: all defaults
  if (!node_.IsMap()) {
    throw core::InputError(ctx_.Locate(node_, path_),
                           fmt::format("expected a mapping of keys, got {}", KindName(node_)));
  }
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      throw core::InputError(ctx_.Locate(it->first, path_), "keys must be plain names");
    }
    const std::string key = it->first.Scalar();
    if (const Entry* first = Find(key)) {
      const int first_line = first->key_node.Mark().line + 1;
      throw core::InputError(
          ctx_.Locate(it->first, Child(key)),
          first_line > 0 ? fmt::format("duplicate key (first at line {}; each key may appear once)",
                                       first_line)
                         : std::string("duplicate key (each key may appear once)"));
    }
    entries_.push_back(Entry{key, it->first, it->second, false});
  }
}

MapReader::Entry* MapReader::Find(const std::string& key) {
  for (auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}
const MapReader::Entry* MapReader::Find(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

std::string MapReader::Child(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool MapReader::Has(const std::string& key) const {
  if (std::find(tested_.begin(), tested_.end(), key) == tested_.end()) tested_.push_back(key);
  return Find(key) != nullptr;
}

bool MapReader::FromOverride(const std::string& key) const {
  for (std::string prefix = Child(key); !prefix.empty();) {
    if (ctx_.overrides.count(prefix) != 0) return true;
    const auto dot = prefix.rfind('.');
    if (dot == std::string::npos) break;
    prefix.resize(dot);
  }
  return false;
}

void MapReader::Ask(const std::string& key) {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.push_back(key);
  ctx_.known_keys.insert(Child(key));
}

void MapReader::RecordSpec(const std::string& key, const KeySpec& given) {
  KeySpec spec = given;
  // Read after Has() said it is there: the default passed is a placeholder, never flown.
  const bool tested = std::find(tested_.begin(), tested_.end(), key) != tested_.end();
  if (tested && spec.default_text != "required" && Find(key) != nullptr)
    spec.default_text = "absent";
  const auto [it, added] = ctx_.key_specs.try_emplace(SchemaPath(Child(key)), spec);
  if (!added) MergeKeySpec(it->second, spec);
}

void MapReader::Known(std::initializer_list<const char*> keys) {
  for (const char* k : keys) Ask(k);
}

const MapReader::Entry* MapReader::Misspelling(const std::string& key) const {
  for (const auto& e : entries_) {
    const bool known = std::find(asked_.begin(), asked_.end(), e.key) != asked_.end();
    if (!e.used && !known &&
        EditDistance(e.key, key) <= std::max<int>(2, static_cast<int>(key.size()) / 3)) {
      return &e;
    }
  }
  return nullptr;
}

core::InputLocation MapReader::Where(const std::string& key) const {
  const Entry* e = Find(key);
  return ctx_.Locate(e != nullptr ? e->value : node_, Child(key));
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  throw core::InputError(Where(key), message);
}

double MapReader::ToNumber(const YAML::Node& n, const std::string& key, const Range& range) const {
  // A distribution in a number's place: this run's draw, or its mean.
  if (n.IsMap() && ctx_.numbers != nullptr) {
    return ctx_.numbers->Resolve(ctx_, n, Child(key), Child(key), range);
  }
  double v = 0.0;
  if (!n.IsScalar() || !ParseDouble(n.Scalar(), v)) {
    const std::string got = n.IsScalar() ? QuoteForMessage(n.Scalar()) : KindName(n);
    throw core::InputError(ctx_.Locate(n, Child(key)),
                           fmt::format("expected a number {}, got {}", range.Describe(), got));
  }
  if (!std::isfinite(v)) {
    throw core::InputError(ctx_.Locate(n, Child(key)),
                           fmt::format("expected a finite number {}, got {}", range.Describe(),
                                       QuoteForMessage(n.Scalar())));
  }
  if (!range.Contains(v)) {
    throw core::InputError(ctx_.Locate(n, Child(key)),
                           fmt::format("value {} out of range: expected {}",
                                       ShortenForMessage(n.Scalar()), range.Describe()));
  }
  return v;
}

namespace {

// A number as the effective configuration shows it: the shortest text that reads back as the
// same double (yaml-cpp's own conversion writes 17 digits: 0.0050000000000000001).
YAML::Node NumberNode(double v) { return YAML::Node(fmt::format("{}", v)); }

}  // namespace

double MapReader::Number(const std::string& key, double default_value, const Range& range) {
  return ReadNumber(key, default_value, range, false);
}

double MapReader::ReadNumber(const std::string& key, double default_value, const Range& range,
                             bool required) {
  Record(key, [&] {
    return KeySpec{"number", range.unit, required ? "required" : NumberNode(default_value).Scalar(),
                   range.Bounds()};
  });
  double v = default_value;
  if (Entry* e = Find(key)) {
    e->used = true;
    v = ToNumber(e->value, key, range);
  }
  effective_[key] = NumberNode(v);
  return v;
}

void MapReader::Missing(const std::string& key, const std::string& expected) {
  ctx_.known_keys.insert(Child(key));
  // This whole mapping is absent because its own key was misspelled: name that key.
  if (!hint_key_.empty()) {
    throw core::InputError(ctx_.Locate(hint_node_, hint_path_),
                           fmt::format("unknown key {} (did you mean '{}'?); {} is required: {}",
                                       QuoteForMessage(hint_key_),
                                       path_.substr(path_.rfind('.') + 1), Child(key), expected));
  }
  // A misspelling of the key is the likelier mistake: name it where it stands. Keys this
  // mapping knows are not misspellings (a reader declares them with Known before reading).
  if (const Entry* e = Misspelling(key)) {
    throw core::InputError(ctx_.Locate(e->key_node, Child(e->key)),
                           fmt::format("unknown key {} (did you mean '{}'?); '{}' is required: {}",
                                       QuoteForMessage(e->key), key, key, expected));
  }
  Fail(key, fmt::format("missing required key '{}' ({})", key, expected));
}

double MapReader::RequiredNumber(const std::string& key, const Range& range) {
  if (Find(key) == nullptr) Missing(key, "expected a number " + range.Describe());
  return ReadNumber(key, 0.0, range, true);
}

bool MapReader::Bool(const std::string& key, bool default_value) {
  Record(key, {"bool", "", default_value ? "true" : "false", "true, false"});
  bool v = default_value;
  if (Entry* e = Find(key)) {
    e->used = true;
    const std::string s = e->value.IsScalar() ? e->value.Scalar() : "";
    if (s == "true") {
      v = true;
    } else if (s == "false") {
      v = false;
    } else {
      Fail(key, fmt::format("expected true or false, got {}",
                            e->value.IsScalar() ? "'" + s + "'" : KindName(e->value)));
    }
  }
  effective_[key] = v;
  return v;
}

std::string MapReader::String(const std::string& key, const std::string& default_value) {
  return ReadString(key, default_value,
                    {"text", "", default_value.empty() ? "\"\"" : default_value, "text"});
}

std::string MapReader::ReadString(const std::string& key, const std::string& default_value,
                                  KeySpec spec) {
  Record(key, [&] { return spec; });
  std::string v = default_value;
  if (Entry* e = Find(key)) {
    e->used = true;
    if (!e->value.IsScalar()) Fail(key, fmt::format("expected text, got {}", KindName(e->value)));
    v = e->value.Scalar();
  }
  effective_[key] = v;
  return v;
}

std::vector<std::pair<std::string, core::InputLocation>> MapReader::StringList(
    const std::string& key, const std::vector<std::string>& default_value) {
  Record(key, [&] {
    return KeySpec{"texts", "", fmt::format("[{}]", fmt::join(default_value, ", ")),
                   "list of texts"};
  });
  std::vector<std::pair<std::string, core::InputLocation>> out;
  YAML::Node eff(YAML::NodeType::Sequence);
  if (Entry* e = Find(key)) {
    e->used = true;
    if (!e->value.IsSequence()) {
      Fail(key, fmt::format("expected a list of texts, got {}", KindName(e->value)));
    }
    for (std::size_t i = 0; i < e->value.size(); ++i) {
      const YAML::Node item = e->value[i];
      const std::string where = fmt::format("{}[{}]", Child(key), i);
      if (!item.IsScalar()) {
        throw core::InputError(ctx_.Locate(item, where),
                               fmt::format("expected text, got {}", KindName(item)));
      }
      out.emplace_back(item.Scalar(), ctx_.Locate(item, where));
      eff.push_back(item.Scalar());
    }
  } else {
    for (const auto& v : default_value) {
      out.emplace_back(v, ctx_.Locate(node_, Child(key)));
      eff.push_back(v);
    }
  }
  effective_[key] = eff;
  return out;
}

std::string MapReader::RequiredString(const std::string& key) {
  if (Find(key) == nullptr) Missing(key, "expected text");
  return ReadString(key, "", {"text", "", "required", "text"});
}

std::string MapReader::Choice(const std::string& key, const std::string& default_value,
                              const std::vector<std::string>& choices) {
  const std::string v =
      ReadString(key, default_value,
                 {"choice", "", default_value, fmt::format("{}", fmt::join(choices, ", "))});
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    Fail(key, fmt::format("'{}' is not one of: {}", v, fmt::join(choices, ", ")));
  }
  return v;
}

std::vector<double> MapReader::Numbers(const std::string& key,
                                       const std::vector<double>& default_value, const Range& range,
                                       const char* shape) {
  Record(key, [&] {
    std::vector<std::string> defaults;
    for (const double x : default_value) defaults.push_back(NumberNode(x).Scalar());
    return KeySpec{"numbers", range.unit, fmt::format("[{}]", fmt::join(defaults, ", ")),
                   fmt::format("{} numbers, each {}", default_value.size(), range.Bounds())};
  });
  std::vector<double> v = default_value;
  const std::size_t n = default_value.size();
  if (Entry* e = Find(key)) {
    e->used = true;
    if (!e->value.IsSequence() || e->value.size() != n) {
      Fail(key,
           fmt::format("expected a list of {} numbers {}{}, got {}", n, shape, range.Describe(),
                       e->value.IsSequence() ? fmt::format("a list of {}", e->value.size())
                                             : KindName(e->value)));
    }
    for (std::size_t i = 0; i < n; ++i) {
      // A dispersed component is its own value, "key[i]", with its own random stream.
      const YAML::Node item = e->value[i];
      v[i] = item.IsMap() && ctx_.numbers != nullptr
                 ? ctx_.numbers->Resolve(ctx_, item, Child(key),
                                         fmt::format("{}[{}]", Child(key), i), range)
                 : ToNumber(item, key, range);
    }
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const double x : v) seq.push_back(NumberNode(x));
  seq.SetStyle(YAML::EmitterStyle::Flow);
  effective_[key] = seq;
  return v;
}

Eigen::Vector3d MapReader::Vector3(const std::string& key, const Eigen::Vector3d& default_value,
                                   const Range& range) {
  const std::vector<double> v =
      Numbers(key, {default_value.x(), default_value.y(), default_value.z()}, range, "[x, y, z] ");
  return {v[0], v[1], v[2]};
}

std::vector<double> MapReader::NumberList(const std::string& key,
                                          const std::vector<double>& default_value,
                                          const Range& range) {
  return Numbers(key, default_value, range, "");
}

std::string MapReader::ExistingFile(const std::string& key) {
  if (Find(key) == nullptr) Missing(key, "expected text");
  const std::string given = ReadString(key, "", {"file", "", "required", "existing file"});
  std::string found;
  if (const auto it = ctx_.found_files.find(given); it != ctx_.found_files.end()) {
    found = it->second;
  } else {
    const fs::path p(given);
    found = (p.is_relative() ? fs::path(ctx_.directory) / p : p).string();
    // A relative path not in the scenario's folder (not even as a dangling link) is looked for
    // along the data path, as JSBSim looks for an aircraft along its aircraft path.
    std::error_code ec;
    const bool searched = p.is_relative() && !fs::exists(fs::symlink_status(found, ec));
    if (searched) {
      for (const std::string& dir : ctx_.data_path) {
        const fs::path candidate = fs::path(dir) / p;
        if (fs::exists(candidate, ec)) {
          found = candidate.string();
          break;
        }
      }
    }
    // Refused here, so that the message points at the key that names the file. A tree read
    // again (a run sampled from a scenario template) has had its files checked and read.
    if (!ctx_.files_checked) {
      try {
        CheckUserFile(found, "data file", std::numeric_limits<std::uintmax_t>::max());
      } catch (const core::InputError& e) {
        Fail(key, fmt::format("{}: {}{}", found, e.message(),
                              searched ? " in the scenario's folder or the data path (data_path, "
                                         "ROCKET6_DATA_PATH, rocket6's data/)"
                                       : ""));
      }
    }
    ctx_.found_files[given] = found;
  }
  // Absolute, so that the effective configuration loads from anywhere.
  effective_[key] = fs::absolute(found).lexically_normal().string();
  return found;
}

int64_t MapReader::Integer(const std::string& key, int64_t default_value, int64_t lo, int64_t hi) {
  Record(key, [&] {
    return KeySpec{"integer", "", std::to_string(default_value), fmt::format("[{}, {}]", lo, hi)};
  });
  int64_t v = default_value;
  if (Entry* e = Find(key)) {
    e->used = true;
    const std::string text = e->value.IsScalar() ? e->value.Scalar() : "";
    std::size_t used = 0;
    bool ok = !text.empty();
    if (ok) {
      try {
        v = std::stoll(text, &used);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || used != text.size()) {
      Fail(key, fmt::format("expected a whole number in [{}, {}], got {}", lo, hi,
                            e->value.IsScalar() ? "'" + text + "'" : KindName(e->value)));
    }
    if (v < lo || v > hi) {
      Fail(key,
           fmt::format("value {} out of range: expected a whole number in [{}, {}]", v, lo, hi));
    }
  }
  effective_[key] = v;
  return v;
}

uint64_t MapReader::Unsigned64(const std::string& key, uint64_t default_value) {
  Record(key, {"integer", "", std::to_string(default_value), "[0, 2^64 - 1]"});
  uint64_t v = default_value;
  if (Entry* e = Find(key)) {
    e->used = true;
    const std::string text = e->value.IsScalar() ? e->value.Scalar() : "";
    // from_chars takes no sign, so "-1" cannot wrap around as it would with stoull.
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
      Fail(key, fmt::format("expected a whole number in [0, {}], got {}",
                            std::numeric_limits<uint64_t>::max(),
                            e->value.IsScalar() ? QuoteForMessage(text) : KindName(e->value)));
    }
  }
  effective_[key] = v;
  return v;
}

std::vector<MapReader> MapReader::MapList(const std::string& key) {
  Record(key, {"list", "", "[]", "list of mappings"});
  std::vector<MapReader> out;
  YAML::Node eff(YAML::NodeType::Sequence);
  if (Entry* e = Find(key)) {
    e->used = true;
    if (!e->value.IsSequence()) {
      Fail(key, fmt::format("expected a list of mappings, got {}", KindName(e->value)));
    }
    for (std::size_t i = 0; i < e->value.size(); ++i) {
      YAML::Node item(YAML::NodeType::Map);
      eff.push_back(item);
      out.emplace_back(ctx_, e->value[i], fmt::format("{}[{}]", Child(key), i), eff[i]);
    }
  }
  effective_[key] = eff;
  return out;
}

MapReader MapReader::Map(const std::string& key) { return ReadMap(key, false); }

MapReader MapReader::ReadMap(const std::string& key, bool required) {
  Record(key, {"mapping", "", required ? "required" : "{}", "mapping"});
  YAML::Node child;
  const Entry* misspelt = nullptr;
  if (Entry* e = Find(key)) {
    e->used = true;
    child = e->value;
  } else {
    misspelt = Misspelling(key);
  }
  YAML::Node eff(YAML::NodeType::Map);
  effective_[key] = eff;
  MapReader out(ctx_, child, Child(key), eff);
  if (misspelt != nullptr) {
    out.hint_key_ = misspelt->key;
    out.hint_node_ = misspelt->key_node;
    out.hint_path_ = Child(misspelt->key);
  }
  return out;
}

MapReader MapReader::RequiredMap(const std::string& key) {
  if (Find(key) == nullptr) Missing(key, "expected a mapping");
  return ReadMap(key, true);
}

void MapReader::Finish() {
  for (const auto& e : entries_) {
    if (e.used) continue;
    std::string best;
    int best_d = 1 << 30;
    for (const auto& k : asked_) {
      const int d = EditDistance(e.key, k);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    std::string msg = fmt::format("unknown key {}", QuoteForMessage(e.key));
    if (!best.empty() && best_d <= std::max<int>(2, static_cast<int>(e.key.size()) / 3)) {
      msg += fmt::format(" (did you mean '{}'?)", best);
    }
    msg += asked_.empty() ? std::string("; this mapping takes no keys here")
                          : fmt::format("; known keys here: {}", fmt::join(asked_, ", "));
    throw core::InputError(ctx_.Locate(e.key_node, Child(e.key)), msg);
  }
}

namespace {

// Checks a YAML event stream for what yaml-cpp lets through (see ParseYamlText) and counts
// the documents and the nodes each expands to.
class YamlChecker : public YAML::EventHandler {
 public:
  YamlChecker(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  int documents() const { return documents_; }
  const YAML::Mark& first_document() const { return first_document_; }
  const YAML::Mark& second_document() const { return second_document_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    ++documents_;
    (documents_ == 1 ? first_document_ : second_document_) = mark;
    open_.clear();
    anchor_sizes_.clear();
    nodes_ = 0;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (anchor >= anchor_sizes_.size() || anchor_sizes_[anchor] == 0) {
      Fail(mark, "an alias may not refer to a node that contains it");
    }
    Add(mark, anchor_sizes_[anchor]);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& /*value*/) override {
    CheckQuoteClosed(mark);
    Leaf(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct OpenNode {
    YAML::Mark mark;
    YAML::anchor_t anchor;
    std::size_t nodes;
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const {
    throw core::InputError({file_, mark.line + 1, mark.column + 1, ""}, message);
  }

  // yaml-cpp ends a quoted scalar that is never closed at the end of the text, silently.
  void CheckQuoteClosed(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return;
    const char quote = text_[mark.pos];
    if (quote != '"' && quote != '\'') return;
    for (std::size_t i = mark.pos + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;  // an escaped character
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is a quote inside single quotes
        } else {
          return;
        }
      }
    }
    Fail(mark, fmt::format("quoted text never closed: no {} after this one", quote));
  }

  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Remember(anchor, 1);
    Add(mark, 1);
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    // The container itself (its size goes to its parent when it closes).
    ++nodes_;
    CheckCount(mark);
    open_.push_back({mark, anchor, 1});
    if (anchor != YAML::NullAnchor) Remember(anchor, 0);  // open: an alias to it is a cycle
  }
  void Close() {
    const OpenNode done = open_.back();
    open_.pop_back();
    Remember(done.anchor, done.nodes);
    if (!open_.empty()) open_.back().nodes += done.nodes;
  }
  void Remember(YAML::anchor_t anchor, std::size_t nodes) {
    if (anchor == YAML::NullAnchor) return;
    if (anchor >= anchor_sizes_.size()) anchor_sizes_.resize(anchor + 1, 0);
    anchor_sizes_[anchor] = nodes;
  }
  void Add(const YAML::Mark& mark, std::size_t nodes) {
    if (!open_.empty()) open_.back().nodes += nodes;
    nodes_ += nodes;
    // The text's own nodes are fewer than its bytes; only aliases can go beyond.
    const std::size_t limit = std::max<std::size_t>(text_.size(), 1000);
    if (nodes_ > limit) {
      Fail(mark, fmt::format("aliases expand the document beyond {} nodes (at most one per byte "
                             "of the file, or 1000)",
                             limit));
    }
    CheckCount(mark);
  }
  // A tree node costs yaml-cpp about a kilobyte: the text is refused before the tree of an
  // absurd count is built (a scenario has a few thousand nodes, the aero deck fewer).
  void CheckCount(const YAML::Mark& mark) const {
    if (nodes_ > kMaxYamlNodes) {
      Fail(mark, fmt::format("more than {} YAML nodes: a scenario or table file holds far fewer",
                             kMaxYamlNodes));
    }
  }

  const std::string& text_;
  const std::string& file_;
  int documents_ = 0;
  YAML::Mark first_document_;
  YAML::Mark second_document_;
  std::vector<OpenNode> open_;
  std::vector<std::size_t> anchor_sizes_;  // by anchor id; 0 while the node is still open
  std::size_t nodes_ = 0;
};

}  // namespace

YAML::Node ParseYamlText(const std::string& text, const std::string& file) {
  CheckText(text, file);
  // The check and the node tree are two passes of yaml-cpp's parser over the same text. On a
  // text of more than a few lines (a scenario, the aero deck) the tree is built on a second
  // thread while this one checks; the check's verdict still comes first, as when the passes
  // run one after the other.
  // yaml-cpp takes a few hundred microseconds per 2 KiB of scenario, a thread tens.
  // Beyond a few MiB the check comes first, so that a text of millions of nodes is refused
  // before its tree takes gigabytes.
  constexpr std::size_t kParallelBytes = 2u << 10;
  constexpr std::size_t kParallelMaxBytes = 4u << 20;
  std::future<YAML::Node> tree;
  if (text.size() >= kParallelBytes && text.size() <= kParallelMaxBytes) {
    tree = std::async(std::launch::async, [&text] { return YAML::Load(text); });
  }
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    YamlChecker checker(text, file);
    // At most two documents are looked at: on some text (a ',' where a block is expected)
    // yaml-cpp yields empty documents without end, none of them moving on.
    while (checker.documents() < 2 && parser.HandleNextDocument(checker)) {
    }
    if (checker.documents() > 1) {
      const YAML::Mark& m = checker.second_document();
      if (m.pos == checker.first_document().pos && m.pos >= 0 &&
          static_cast<std::size_t>(m.pos) < text.size()) {
        throw core::InputError({file, m.line + 1, m.column + 1, ""},
                               fmt::format("YAML syntax error: unexpected {}",
                                           QuoteForMessage(text.substr(m.pos, 1))));
      }
      throw core::InputError({file, m.line + 1, m.column + 1, ""},
                             "a second YAML document (or text after the end of the first): "
                             "the file must hold exactly one");
    }
    return tree.valid() ? tree.get() : YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own message for this is "bad file".
    throw core::InputError({file, e.mark.line + 1, e.mark.column + 1, ""},
                           "YAML nested too deeply for the parser");
  } catch (const YAML::Exception& e) {
    throw core::InputError({file, e.mark.line + 1, e.mark.column + 1, ""},
                           fmt::format("YAML syntax error: {}", e.msg));
  }
}

YAML::Node ParseScenarioText(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYamlText(text, file);
  if (!root.IsMap()) {
    const std::string got = root.IsNull() ? std::string("no content") : KindName(root);
    throw core::InputError(
        {file, 1, 1, ""},
        fmt::format("expected a YAML mapping of scenario sections at the top level, got {}", got));
  }
  return root;
}

YAML::Node LoadYamlFile(const std::string& file) {
  return ParseScenarioText(ReadUserFile(file, "scenario file", kMaxScenarioFileBytes), file);
}

void ApplyOverrides(YAML::Node& root, const std::vector<std::string>& overrides, ReaderContext& ctx,
                    const OverrideCompletion& complete) {
  for (const auto& ov : overrides) {
    const std::string origin = "--set " + ov;
    const auto eq = ov.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw core::InputError({origin, 0, 0, ""}, "expected --set path.to.key=value");
    }
    const std::string path = ov.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(ov.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw core::InputError({origin, 0, 0, path}, fmt::format("bad value: {}", e.msg));
    }
    // What yaml-cpp lets through is refused as in a file: text after the value (a second
    // document), control characters, alias bombs.
    try {
      value = ParseYamlText(ov.substr(eq + 1), origin);
    } catch (const core::InputError& e) {
      throw core::InputError({origin, 0, 0, path}, fmt::format("bad value: {}", e.message()));
    }
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
      const auto dot = path.find('.', start);
      parts.push_back(path.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    YAML::Node cur = root;
    std::string walked;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      // A part is "key" or "key[index]" (an entry of a list, which must exist).
      std::string key = parts[i];
      long index = -1;
      if (const auto open = key.find('['); open != std::string::npos) {
        const auto close = key.find(']', open);
        std::size_t used = 0;
        try {
          index = std::stol(key.substr(open + 1, close - open - 1), &used);
        } catch (const std::exception&) {
          index = -1;
        }
        if (close != key.size() - 1 || used != close - open - 1 || index < 0) {
          throw core::InputError({origin, 0, 0, path},
                                 fmt::format("bad list index in '{}' (expected key[N])", key));
        }
        key.resize(open);
      }
      if (key.empty()) throw core::InputError({origin, 0, 0, path}, "empty key in path");
      if (!walked.empty()) walked += ".";
      walked += parts[i];
      const bool last = i + 1 == parts.size();
      if (index >= 0) {
        YAML::Node list = cur[key];
        if (!list.IsSequence() || static_cast<std::size_t>(index) >= list.size()) {
          throw core::InputError({origin, 0, 0, walked},
                                 fmt::format("no entry [{}] (the scenario's {} has {})", index, key,
                                             list.IsSequence() ? list.size() : 0));
        }
        if (last) {
          if (complete) complete(static_cast<const YAML::Node&>(list)[index], value);
          list[index] = value;
        } else {
          YAML::Node next = list[index];
          if (!next.IsMap()) {
            throw core::InputError({origin, 0, 0, walked},
                                   "is not a mapping, so it has no key " + parts[i + 1]);
          }
          cur.reset(next);
        }
      } else if (last) {
        // A const look-up: operator[] of a non-const node would add the key.
        if (complete) complete(static_cast<const YAML::Node&>(cur)[key], value);
        cur[key] = value;
      } else {
        YAML::Node next = cur[key];
        if (!next.IsDefined() || next.IsNull()) {
          cur[key] = YAML::Node(YAML::NodeType::Map);
          next = cur[key];
        } else if (!next.IsMap()) {
          throw core::InputError({origin, 0, 0, walked},
                                 "is not a mapping, so it has no key " + parts[i + 1]);
        }
        cur.reset(next);
      }
    }
    ctx.overrides[path] = origin;
  }
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace rocket6::config
