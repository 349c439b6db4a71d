// Progress of a campaign on stderr: a bar with rate and ETA on a terminal, plain lines
// otherwise (logs, CI).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace rocket6::mc {

class Progress {
 public:
  /// total runs of the campaign, of which already_done were finished before (resume).
  /// tty: redraw one bar line in place; else print a line at every 5 %, at least one a
  /// minute between them, and one at the end.
  /// `command` and `unit` name the lines ("rocket6 mc: 5/100 runs", "rocket6 sweep: 2/9 points").
  Progress(std::FILE* out, bool tty, int64_t total, int64_t already_done,
           const char* command = "rocket6 mc", const char* unit = "runs");

  /// done: runs finished in all (including already_done); failed: those not completed.
  /// Draws at most every 0.2 s on a terminal.
  void Update(int64_t done, int64_t failed);
  /// The last state, and a newline after the bar.
  void Finish(int64_t done, int64_t failed);

 private:
  void Draw(int64_t done, int64_t failed, bool final);

  std::FILE* out_;
  bool tty_;
  int64_t total_;
  int64_t already_done_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  int64_t last_step_ = -1;  ///< last 5 % step printed (plain lines)
  const char* command_;
  const char* unit_;
};

}  // namespace rocket6::mc
