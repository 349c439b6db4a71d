// The one table of the numbers a run yields and the names each output gives them: runs.csv's
// result columns and summary.json's "insertion" are both written from it.
#pragma once

#include <array>
#include <optional>

#include "output/run_record.hpp"

namespace rocket6::output {

/// One number of a run's result.
struct ResultField {
  const char* runs_column;  ///< its runs.csv column, or nullptr
  /// Its key in summary.json's "insertion" ("navigation.<key>": in insertion.navigation), or
  /// nullptr. Every summary field is a number of the insertion.
  const char* summary_key;
  std::optional<double> (*value)(const RunRecord&);  ///< empty when the run has none
};

/// In runs.csv's column order (summary.json's keys are sorted by name).
extern const std::array<ResultField, 20> kResultFields;

}  // namespace rocket6::output
