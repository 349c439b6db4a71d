#include "scenario/data_files.hpp"

namespace rocket6::scenario {

const TableSet& DataFiles::Tables(const std::string& file) {
  auto& entry = tables_[file];
  if (!entry) {
    entry = std::make_shared<const TableSet>(reader_ ? reader_(file) : LoadTableFile(file));
  }
  return *entry;
}

const config::NumericCsv& DataFiles::Csv(const std::string& file) {
  auto& entry = csv_[file];
  if (!entry) entry = std::make_shared<const config::NumericCsv>(config::ReadNumericCsv(file));
  return *entry;
}

}  // namespace rocket6::scenario
