#include "output/plot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string_view>

#include "core/error.hpp"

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

std::string PlotScript(const char* env, const std::string& built_in) {
  const char* set = std::getenv(env);
  return set != nullptr ? set : built_in;
}

int PlotCommand(const PlotRequest& opt) {
  if (opt.columns.empty()) {
    if (opt.dirs.size() != 1 || !opt.out.empty()) {
      throw core::InputError({"plot", 0, 0, ""}, "several directories and --out go with --columns");
    }
    return Plot(opt.dirs[0], opt.script);
  }
  std::vector<std::string> args = opt.dirs;
  args.insert(args.end(), {"--columns", opt.columns});
  if (!opt.out.empty()) {
    // The figure goes where it was asked for, never over a file it did not draw.
    if (std::filesystem::exists(opt.out) && !opt.overwrite) {
      throw core::InputError({opt.out, 0, 0, ""},
                             "exists: refusing to replace it (another --out, or --overwrite)");
    }
    args.insert(args.end(), {"--out", opt.out});
  }
  return PlotWith(args, opt.script);
}

}  // namespace rocket6::output
