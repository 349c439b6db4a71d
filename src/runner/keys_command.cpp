#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "runner/commands.hpp"
#include "scenario/key_schema.hpp"

namespace rocket6::runner {
namespace {

// A column no wider than `cap`: a longer value pushes only its own line out.
std::size_t Width(const std::vector<scenario::KeyRow>& rows, std::size_t cap,
                  std::string (*field)(const scenario::KeyRow&)) {
  std::size_t w = 0;
  for (const auto& r : rows) w = std::max(w, field(r).size());
  return std::min(w, cap);
}

std::string PathOf(const scenario::KeyRow& r) { return r.path; }
std::string UnitOf(const scenario::KeyRow& r) { return r.spec.unit.empty() ? "-" : r.spec.unit; }
std::string DefaultOf(const scenario::KeyRow& r) {
  return r.spec.default_text.empty() ? "-" : r.spec.default_text;
}
std::string AllowedOf(const scenario::KeyRow& r) {
  return r.spec.allowed.empty() ? "-" : r.spec.allowed;
}

void PrintTable(const std::vector<scenario::KeyRow>& rows) {
  // Paths are long and shared prefixes make them easy to scan; the other columns are capped
  // so that most lines stay within 100 columns.
  const std::size_t wp = Width(rows, 48, PathOf), wu = Width(rows, 8, UnitOf);
  const std::size_t wd = Width(rows, 12, DefaultOf), wa = Width(rows, 16, AllowedOf);
  for (const auto& r : rows) {
    fmt::print("{:<{}} {:<{}} {:<{}} {:<{}} {}\n", PathOf(r), wp, UnitOf(r), wu, DefaultOf(r), wd,
               AllowedOf(r), wa, r.meaning);
  }
}

void PrintJson(const std::vector<scenario::KeyRow>& rows) {
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& r : rows) {
    keys.push_back({{"key", r.path},
                    {"kind", r.spec.kind},
                    {"unit", r.spec.unit},
                    {"default", r.spec.default_text},
                    {"allowed", r.spec.allowed},
                    {"meaning", std::string(r.meaning)}});
  }
  fmt::print("{}\n", keys.dump(1));
}

}  // namespace

int KeysCommand(const std::string& prefix, bool json, const std::string& data_dir) {
  // The shipped scenarios/ sits beside data/, in the source tree and in the Python package.
  const std::string scenarios = (std::filesystem::path(data_dir) / ".." / "scenarios").string();
  const auto rows = scenario::KeysUnder(scenario::WalkKeys(scenarios, data_dir), prefix);
  json ? PrintJson(rows) : PrintTable(rows);
  return 0;
}

}  // namespace rocket6::runner
