// libFuzzer target: the DAVE-ML (AIAA S-119) reader (daveml/reader) on arbitrary bytes. Every
// input must either compile or be refused with core::InputError; anything else (a crash, a
// sanitizer report, another exception, a hang) is a bug. A model that compiles is evaluated
// with its inputs at a few values (inside and far outside any table, and NaN) and on its own
// check cases: evaluation must not crash whatever the values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "daveml/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rocket6::daveml::Model m = rocket6::daveml::ParseModel(text, "fuzz.dml");
    const double probes[] = {0.0, 1.0, -1e6, 1e6, std::numeric_limits<double>::quiet_NaN()};
    for (const double x : probes) {
      std::vector<double> v = m.InitialValues();
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (m.variables()[i].Settable() && !m.variables()[i].has_initial) v[i] = x;
      }
      m.Evaluate(v);
    }
    for (const auto& shot : m.check_cases()) {
      std::vector<double> v = m.InitialValues();
      for (const auto& in : shot.inputs) v[*m.Find(in.name)] = in.value;
      m.Evaluate(v);
    }
  } catch (const rocket6::core::InputError&) {
    // A refusal with a message: what bad input must get.
  }
  return 0;
}
