// What the file-based fuzz targets share: a scratch directory of their own, and writing an
// input where the reader under test expects its file. A failure of either is the fuzzing
// machine's, not a finding: it aborts with a message.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace rocket6::fuzz {

/// A new directory TMP/<prefix>XXXXXX.
inline std::filesystem::path MakeWorkDir(const std::string& prefix) {
  std::string work = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (::mkdtemp(work.data()) == nullptr) {
    std::perror("mkdtemp");
    std::abort();
  }
  return work;
}

/// Writes text to file, replacing it.
inline void WriteFile(const std::string& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", file.c_str());
    std::abort();
  }
}

}  // namespace rocket6::fuzz
