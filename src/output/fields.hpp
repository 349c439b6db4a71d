// The tables of the numbers a run yields and the names each output gives them: the
// trajectory's columns (trajectory.csv, summary.json's "final"), and the result of a run
// (runs.csv's result columns, summary.json's "insertion"). Every output is written from these.
#pragma once

#include <array>
#include <optional>

#include "output/run_record.hpp"

namespace rocket6::output {

/// One trajectory column: its name (with unit) and where its value sits in an Observation.
struct Column {
  const char* name;
  double sim::Observation::*value;
};

/// The trajectory.csv columns in order. The first sixteen names are a published contract
/// (see README): outside tools rely on them.
extern const std::array<Column, 83> kTrajectoryColumns;

/// One number of a run's result.
struct ResultField {
  const char* runs_column;  ///< its runs.csv column, or nullptr
  /// Its key in summary.json's "insertion" ("navigation.<key>": in insertion.navigation), or
  /// nullptr. Every summary field is a number of the insertion.
  const char* summary_key;
  std::optional<double> (*value)(const RunRecord&);  ///< empty when the run has none
};

/// In runs.csv's column order (summary.json's keys are sorted by name).
extern const std::array<ResultField, 32> kResultFields;

}  // namespace rocket6::output
