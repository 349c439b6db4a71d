// The data files a scenario names (table files, wind tables), read and parsed once per
// scenario template and shared, read-only, by every run sampled from it.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/csv.hpp"
#include "daveml/model.hpp"
#include "scenario/table_files.hpp"

namespace rocket6::scenario {

/// Parsed data files by path. A run sampled from a template finds every file its reading asks
/// for already parsed (the same tree names the same files), so it opens none. A copy shares the
/// parsed files (immutable) with the original, so a run sampled from a template copies a few
/// pointers, not the tables.
/// Reads one table file (LoadTableFile when empty). A front end may pass one that reads other
/// formats too: the runner's also reads the original's CADAC table decks (.asc), converted.
using TableReader = std::function<TableSet(const std::string& file)>;

class DataFiles {
 public:
  explicit DataFiles(TableReader reader = {}) : reader_(std::move(reader)) {}
  /// The tables of a rocket6 table file (LoadTableFile), read at the first request.
  const TableSet& Tables(const std::string& file);
  /// A numeric CSV file (config::ReadNumericCsv), read at the first request.
  const config::NumericCsv& Csv(const std::string& file);
  /// Every file read so far (the inputs no output may replace).
  std::vector<std::string> Paths() const;
  /// A DAVE-ML model file (daveml::ParseModel), read at the first request.
  std::shared_ptr<const daveml::Model> DaveMl(const std::string& file);

 private:
  TableReader reader_;
  std::map<std::string, std::shared_ptr<const TableSet>> tables_;
  std::map<std::string, std::shared_ptr<const config::NumericCsv>> csv_;
  std::map<std::string, std::shared_ptr<const daveml::Model>> daveml_;
};

}  // namespace rocket6::scenario
