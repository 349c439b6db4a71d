#include "output/plot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace rocket6::output {
namespace {

// Quotes a string for the POSIX shell.
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int Plot(const std::string& dir, const std::string& script) {
  if (!std::filesystem::is_regular_file(script)) {
    fmt::print(stderr, "rocket6: error: plot script not found: {}\n", script);
    return 1;
  }
  const int status =
      std::system(("/usr/bin/python3 " + ShellQuote(script) + " " + ShellQuote(dir)).c_str());
  if (status == -1 || !WIFEXITED(status)) return 1;
  return WEXITSTATUS(status);
}

}  // namespace rocket6::output
