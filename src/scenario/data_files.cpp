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

std::vector<std::string> DataFiles::Paths() const {
  std::vector<std::string> out;
  for (const auto& [file, t] : tables_) out.push_back(file);
  for (const auto& [file, c] : csv_) out.push_back(file);
  return out;
}

}  // namespace rocket6::scenario
