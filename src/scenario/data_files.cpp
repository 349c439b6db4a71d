#include "scenario/data_files.hpp"

#include "config/text_file.hpp"
#include "daveml/reader.hpp"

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
  for (const auto& [file, m] : daveml_) out.push_back(file);
  return out;
}

std::shared_ptr<const daveml::Model> DataFiles::DaveMl(const std::string& file) {
  auto& entry = daveml_[file];
  if (!entry) {
    // The NASA models are 4-200 kB; 64 MiB leaves room and bounds the parse.
    const std::string text = config::ReadUserFile(file, "DAVE-ML file", 64u << 20);
    config::CheckText(text, file);
    entry = std::make_shared<const daveml::Model>(daveml::ParseModel(text, file));
  }
  return entry;
}

}  // namespace rocket6::scenario
