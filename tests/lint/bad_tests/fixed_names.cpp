// Lint example (tests/lint/check_tests.py must find the three lines below); not compiled.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
TEST(Bad, FixedNames) {
  std::ofstream("/tmp/deck.asc") << "TITLE x\n";
  std::ofstream(testing::TempDir() + "weather.asc") << "\n";
  std::ofstream(std::filesystem::temp_directory_path() / "runs.csv") << "a\n";
}
