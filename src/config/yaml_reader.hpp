#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace rocket6::config {

/// An end of a Range that does not bound (numbers are finite: the readers refuse inf and nan).
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// Allowed interval of a number, for validation and for the error message.
struct Range {
  double lo = -kUnbounded;
  double hi = kUnbounded;
  bool lo_open = false;  ///< lo itself not allowed
  bool hi_open = false;
  const char* unit = "";

  bool Contains(double v) const;
  /// The bounds and the unit: "in (0, 1] (s)".
  std::string Describe() const;
  /// The bounds alone: "in (0, 1]", "> 0", "any finite value".
  std::string Bounds() const;
};
/// Common ranges.
Range Positive(const char* unit);
Range NonNegative(const char* unit);
Range Between(double lo, double hi, const char* unit);

struct ReaderContext;

/// What the schema says of one key, as a reader was asked for it: the loader's own calls are
/// the table of units, defaults and ranges (rocket6 keys, scenario/key_schema.hpp).
struct KeySpec {
  std::string kind;  ///< number, numbers, integer, bool, choice, text, texts, file, mapping, list
  std::string unit;  ///< Range::unit; empty when the key has none
  std::string default_text;  ///< as the effective configuration writes it, or "required"
  std::string allowed;       ///< Range::Bounds, the choices, "true, false", ...
  bool operator==(const KeySpec&) const = default;
};
/// `into` widened by `other`: each field that differs lists both ("a | b"), as a key read on
/// several list entries or by several scenarios may have another default on each.
void MergeKeySpec(KeySpec& into, const KeySpec& other);
/// A dotted key with its list indices dropped: "vehicle.stages[1].isp_s" ->
/// "vehicle.stages[].isp_s", the form docs/scenarios.md and rocket6 keys name it by.
std::string SchemaPath(const std::string& dotted);

/// Resolves a number written as a mapping (a distribution: scenario/dispersion.hpp). The
/// config readers know no distributions; a reader whose context has no resolver refuses a
/// mapping in a number's place like any other non-number.
class NumberResolver {
 public:
  virtual ~NumberResolver() = default;
  /// The value of the mapping `node` at `key_path`, checked against `range`; `locate_path`
  /// names the key whose --set option (if any) supplied it.
  virtual double Resolve(const ReaderContext& ctx, const YAML::Node& node,
                         const std::string& locate_path, const std::string& key_path,
                         const Range& range) = 0;
};

/// Shared by all readers of one document: where it came from, which keys came from --set.
struct ReaderContext {
  std::string file;
  std::string directory;  ///< for resolving relative data-file paths
  /// Where a data file given by a relative path is looked for when it is not in `directory`,
  /// in order (docs/scenarios.md, "Where data files are found").
  std::vector<std::string> data_path;
  /// Each data file found: its path as written -> the path it was found at. A tree read again
  /// (files_checked) finds its files where the first reading did.
  std::map<std::string, std::string> found_files;
  std::map<std::string, std::string> overrides;  ///< dotted path -> "--set path=value"
  std::set<std::string> known_keys;              ///< every dotted key the schema asked about
  /// Each key read, by SchemaPath: what the reader was asked (declared keys have none).
  std::map<std::string, KeySpec> key_specs;
  /// Whether key_specs is filled: not for a campaign's drawn runs, whose template's reading
  /// has recorded them (formatting each default and range is most of a number's reading).
  bool record_key_specs = true;
  /// The data files this document names were checked (and read) by an earlier reading of the
  /// same tree: MapReader::ExistingFile only resolves their paths.
  bool files_checked = false;
  /// Resolves a distribution written in a number's place; may be null.
  NumberResolver* numbers = nullptr;

  /// Location of a node for messages; a node that came from --set is named by its option.
  core::InputLocation Locate(const YAML::Node& node, const std::string& path) const;
};

/// Strict reader of one YAML mapping. Every Get records its key as known and copies the value
/// used (default filled in) into the effective-configuration node; Finish() rejects keys that
/// were never asked for, naming the closest known one.
class MapReader {
 public:
  MapReader(ReaderContext& ctx, const YAML::Node& node, std::string path, YAML::Node effective);

  double Number(const std::string& key, double default_value, const Range& range);
  double RequiredNumber(const std::string& key, const Range& range);
  bool Bool(const std::string& key, bool default_value);
  std::string String(const std::string& key, const std::string& default_value);
  std::string RequiredString(const std::string& key);
  /// One of the listed choices; default_value must be one of them.
  std::string Choice(const std::string& key, const std::string& default_value,
                     const std::vector<std::string>& choices);
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& default_value,
                          const Range& range);
  /// A list of exactly as many numbers as default_value holds.
  std::vector<double> NumberList(const std::string& key, const std::vector<double>& default_value,
                                 const Range& range);
  /// A required path to an existing regular file: as written when absolute; when relative, in
  /// the scenario's folder, else in the first directory of the data path that has it. The
  /// effective configuration records the absolute path found.
  std::string ExistingFile(const std::string& key);
  /// A whole number in [lo, hi].
  int64_t Integer(const std::string& key, int64_t default_value, int64_t lo, int64_t hi);
  /// A whole number in [0, 2^64 - 1] (seeds).
  uint64_t Unsigned64(const std::string& key, uint64_t default_value);
  /// A list of texts (absent = default_value), each with where it stands (for messages).
  std::vector<std::pair<std::string, core::InputLocation>> StringList(
      const std::string& key, const std::vector<std::string>& default_value);
  /// A nested mapping (absent = empty mapping, all defaults).
  MapReader Map(const std::string& key);
  /// A nested mapping that must be present.
  MapReader RequiredMap(const std::string& key);
  /// A list of mappings (absent = empty list), each read by its own MapReader ("key[i]").
  std::vector<MapReader> MapList(const std::string& key);
  bool Has(const std::string& key) const;
  /// Whether key's value came from a --set option (it, or a mapping above it, was overridden).
  bool FromOverride(const std::string& key) const;
  /// Declares keys of this mapping before they are read: optional keys read only when present
  /// (Has), and keys read after a required one, so that they are known for "did you mean"
  /// hints (a known key is never taken for a misspelling) and the documentation check.
  void Known(std::initializer_list<const char*> keys);

  /// Rejects unknown keys. Call once every key of this mapping has been read.
  void Finish();

  /// Where key stands (or this mapping, when the key is absent), for a refusal made later.
  core::InputLocation Where(const std::string& key) const;
  /// Throws InputError located at key (or at this mapping when the key is absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const std::string& path() const { return path_; }

 private:
  // The list readers' one body: exactly default_value.size() numbers; `shape` goes into the
  // message after the count ("[x, y, z] " for Vector3).
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& default_value,
                              const Range& range, const char* shape);
  // The readers' bodies; `required`: the key has no default (the spec says so).
  double ReadNumber(const std::string& key, double default_value, const Range& range,
                    bool required);
  std::string ReadString(const std::string& key, const std::string& default_value, KeySpec spec);
  MapReader ReadMap(const std::string& key, bool required);
  /// Records key as known and, where the context records them, its spec (SchemaPath of its
  /// dotted path), merged with what it had; make_spec() forms the spec only then.
  template <class MakeSpec>
  void Record(const std::string& key, MakeSpec&& make_spec) {
    Ask(key);
    if (ctx_.record_key_specs) RecordSpec(key, make_spec());
  }
  void Record(const std::string& key, const KeySpec& spec) {
    Record(key, [&] { return spec; });
  }
  void RecordSpec(const std::string& key, const KeySpec& spec);
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
    bool used = false;
  };
  Entry* Find(const std::string& key);
  const Entry* Find(const std::string& key) const;
  /// Records key as one this mapping knows.
  void Ask(const std::string& key);
  /// An unread entry that is no known key of this mapping and is close to key, or nullptr.
  const Entry* Misspelling(const std::string& key) const;
  std::string Child(const std::string& key) const;
  [[noreturn]] void Missing(const std::string& key, const std::string& expected);
  double ToNumber(const YAML::Node& n, const std::string& key, const Range& range) const;

  ReaderContext& ctx_;
  YAML::Node node_;
  std::string path_;
  YAML::Node effective_;
  std::vector<Entry> entries_;
  std::vector<std::string> asked_;
  /// Keys Has() was asked about before they were read: a key read only when present has no
  /// default of its own (its absence means something else), which its KeySpec says ("absent").
  mutable std::vector<std::string> tested_;
  // Set when this mapping is absent and the parent has a close unknown key: that key.
  std::string hint_key_;
  YAML::Node hint_node_;
  std::string hint_path_;
};

/// Largest scenario file accepted (a scenario is a few kilobytes).
inline constexpr std::uintmax_t kMaxScenarioFileBytes = 16u << 20;
/// The most nodes a YAML text may expand to (ParseYamlText), counted before its tree is built.
inline constexpr std::size_t kMaxYamlNodes = 1000000;

/// Parses YAML text holding at most one document (none: a null node), strictly. Refused, as
/// InputError with file, line and column: text that is not text (config/text_file.hpp), syntax
/// errors, a quoted string never closed (yaml-cpp would run it to the end of the file), a
/// second document (yaml-cpp would drop it), an alias to a node that contains it, and
/// aliases expanding the document to more nodes than the text has bytes (so that reading it
/// stays linear in its size), and more than kMaxYamlNodes nodes (refused before the tree is
/// built, so that memory stays bounded).
YAML::Node ParseYamlText(const std::string& text, const std::string& file);

/// Parses a scenario's text (ParseYamlText); the document must be a mapping of sections.
YAML::Node ParseScenarioText(const std::string& text, const std::string& file);

/// Reads a scenario file (config/text_file.hpp: ReadUserFile) and parses it (ParseScenarioText).
YAML::Node LoadYamlFile(const std::string& file);

/// Applies "dotted.path=value" overrides (value parsed as YAML) to a document, recording each
/// in ctx.overrides. A key inside a mapping is set in it (the mapping's other keys stay); a
/// value given whole replaces the key's. A malformed override throws InputError naming the
/// option. `complete`, when given, is called with the node an override replaces (undefined
/// for a new key) and the value about to replace it, which it may complete.
using OverrideCompletion = std::function<void(const YAML::Node& before, YAML::Node& value)>;
void ApplyOverrides(YAML::Node& root, const std::vector<std::string>& overrides, ReaderContext& ctx,
                    const OverrideCompletion& complete = {});

/// User text for a message: control characters escaped (\n, \x01), so that the message stays
/// one line, and cut after 60 bytes ("...") so that garbage does not flood it.
std::string ShortenForMessage(std::string_view text);
/// ShortenForMessage in single quotes.
std::string QuoteForMessage(std::string_view text);

/// "a mapping", "a list", "text", ... for messages about a node of the wrong kind.
const char* KindName(const YAML::Node& n);

/// Levenshtein distance, for "did you mean" hints.
int EditDistance(const std::string& a, const std::string& b);

}  // namespace rocket6::config
