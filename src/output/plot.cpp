#include "output/plot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace rocket6::output {

std::string ShellQuote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::string_view("_./=:,+-@%").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int Plot(const std::string& dir, const std::string& script) { return PlotWith({dir}, script); }

int PlotWith(const std::vector<std::string>& args, const std::string& script) {
  if (!std::filesystem::is_regular_file(script)) {
    fmt::print(stderr, "rocket6: error: plot script not found: {}\n", script);
    return 1;
  }
  std::string command = "/usr/bin/python3 ";
  command += ShellQuote(script);
  for (const auto& a : args) {
    command += ' ';
    command += ShellQuote(a);
  }
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return 1;
  return WEXITSTATUS(status);
}

}  // namespace rocket6::output
