// The data files a scenario names (table files, wind tables), read and parsed once per
// scenario template and shared, read-only, by every run sampled from it.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "config/csv.hpp"
#include "daveml/model.hpp"
#include "scenario/table_files.hpp"

namespace rocket6::scenario {

/// Parsed data files by path. A run sampled from a template finds every file its reading asks
/// for already parsed (the same tree names the same files), so it opens none. A copy shares the
/// parsed files (immutable) with the original, so a run sampled from a template copies a few
/// pointers, not the tables.
class DataFiles {
 public:
  /// The tables of a rocket6 table file (LoadTableFile), read at the first request.
  const TableSet& Tables(const std::string& file);
  /// A numeric CSV file (config::ReadNumericCsv), read at the first request.
  const config::NumericCsv& Csv(const std::string& file);
  /// A DAVE-ML model file (daveml::ParseModel), read at the first request.
  std::shared_ptr<const daveml::Model> DaveMl(const std::string& file);

 private:
  std::map<std::string, std::shared_ptr<const TableSet>> tables_;
  std::map<std::string, std::shared_ptr<const config::NumericCsv>> csv_;
  std::map<std::string, std::shared_ptr<const daveml::Model>> daveml_;
};

}  // namespace rocket6::scenario
