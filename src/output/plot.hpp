// Figures of a run or campaign directory, drawn by the plot script (tools/rocket6_plot.py).
#pragma once

#include <string>
#include <vector>

namespace rocket6::output {

/// Runs `script` on `dir` with Debian's /usr/bin/python3 (which sees python3-matplotlib):
/// RUN_DIR/trajectory.png of a run; insertion_errors.png and traces.png of a campaign.
/// Returns the script's exit status (1 when it could not be run or is missing, with a
/// message on stderr).
int Plot(const std::string& dir, const std::string& script);

/// Runs `script` with `args` (RUN_DIR..., options) as Plot does.
int PlotWith(const std::vector<std::string>& args, const std::string& script);

/// `s` as one word of the POSIX shell: as it is when it needs no quotes, else in single quotes.
std::string ShellQuote(const std::string& s);

}  // namespace rocket6::output
