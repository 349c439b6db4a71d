// libFuzzer target: the rocket6 table-file reader (scenario/table_files) on arbitrary bytes.
// Every input must either load or be refused with core::InputError; anything else (a crash,
// a sanitizer report, another exception, a hang) is a bug. The tables of a file that loads
// are evaluated inside, at and beyond their breakpoints, where they must give finite values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "scenario/table_files.hpp"

namespace {

// Arguments on one axis: below, at and between the breakpoints, and beyond the last.
std::vector<double> Probes(const std::vector<double>& x) {
  std::vector<double> p{x.front() - 1.0, x.back() + 1.0};
  for (std::size_t i = 0; i < x.size(); ++i) {
    p.push_back(x[i]);
    if (i + 1 < x.size()) p.push_back(0.5 * (x[i] + x[i + 1]));
  }
  if (p.size() > 16) p.resize(16);  // keep each input's work bounded
  return p;
}

void ExpectFinite(double v, const std::string& table) {
  if (!std::isfinite(v)) {
    std::fprintf(stderr, "table %s gives a non-finite value\n", table.c_str());
    std::abort();
  }
}

void Evaluate(const rocket6::scenario::TableRecord& t) {
  if (const auto* t1 = std::get_if<rocket6::core::Table1D>(&t.table)) {
    for (double a : Probes(t1->x())) ExpectFinite(t1->Eval(a), t.name);
  } else if (const auto* t2 = std::get_if<rocket6::core::Table2D>(&t.table)) {
    for (double a : Probes(t2->x1())) {
      for (double b : Probes(t2->x2())) ExpectFinite(t2->Eval(a, b), t.name);
    }
  } else if (const auto* t3 = std::get_if<rocket6::core::Table3D>(&t.table)) {
    for (double a : Probes(t3->x1())) {
      for (double b : Probes(t3->x2())) {
        for (double c : Probes(t3->x3())) ExpectFinite(t3->Eval(a, b, c), t.name);
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rocket6::scenario::TableSet set = rocket6::scenario::ParseTableFile(text, "fuzz.yaml");
    for (const auto& t : set.tables()) Evaluate(t);
  } catch (const rocket6::core::InputError&) {
    // A refusal with a message: what bad input must get.
  }
  return 0;
}
