// A directory of the test's own: made fresh (mkdtemp, a unique name) under the system's
// temporary directory ($TMPDIR, else /tmp) and removed with everything in it when the test
// ends. Tests write only here, never under fixed names in a shared directory: two suites at
// once (two clones, ctest -j) cannot overwrite each other's files, and a file left by an
// earlier run cannot make a test pass (issue 26; tests/lint/check_tests.py keeps it so).
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

namespace rocket6::testing_support {

class ScratchDir {
 public:
  // `label` goes into the name (rocket6_LABEL_XXXXXX), so that a directory left by a crashed
  // test says whose it is; by default the running test's suite and name.
  explicit ScratchDir(std::string label = CurrentTestName()) {
    for (char& c : label) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("rocket6_" + label + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot make a scratch directory " + pattern);
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::string str() const { return path_.string(); }

  // Writes `text` (bytes as given) to NAME inside the directory; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  static std::string CurrentTestName() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    if (info == nullptr) return "test";
    return std::string(info->test_suite_name()) + "_" + info->name();
  }
  std::filesystem::path path_;
};

}  // namespace rocket6::testing_support
