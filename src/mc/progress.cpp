#include "mc/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

namespace rocket6::mc {
namespace {

std::string Duration(double s) {
  if (!(s >= 0.0) || s > 1e7) return "--:--";
  const auto total = static_cast<int64_t>(s + 0.5);
  if (total >= 3600) {
    return fmt::format("{}:{:02}:{:02}", total / 3600, (total / 60) % 60, total % 60);
  }
  return fmt::format("{}:{:02}", total / 60, total % 60);
}

}  // namespace

Progress::Progress(std::FILE* out, bool tty, int64_t total, int64_t already_done,
                   const char* command, const char* unit)
    : out_(out),
      tty_(tty),
      total_(total),
      already_done_(already_done),
      start_(std::chrono::steady_clock::now()),
      command_(command),
      unit_(unit) {}

void Progress::Update(int64_t done, int64_t failed) {
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    Draw(done, failed, false);
    return;
  }
  // A line at every 5 %, and at least one a minute between them: a 10^6-point sweep's 5 % can
  // take hours, and a log that stays silent that long reads as a hang.
  const int64_t step = total_ > 0 ? done * 20 / total_ : 20;
  const bool quiet_too_long = now - last_draw_ >= std::chrono::seconds(60);
  if ((step != last_step_ || quiet_too_long) && done < total_) {
    last_step_ = step;
    last_draw_ = now;
    Draw(done, failed, false);
  }
}

void Progress::Finish(int64_t done, int64_t failed) { Draw(done, failed, true); }

void Progress::Draw(int64_t done, int64_t failed, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The rate counts only this invocation's runs, so a resumed campaign's ETA is honest.
  const int64_t ran = done - already_done_;
  const double rate = elapsed > 0.0 ? ran / elapsed : 0.0;
  const double eta = rate > 0.0 ? (total_ - done) / rate : -1.0;
  const std::string failed_text = failed > 0 ? fmt::format(", {} failed", failed) : "";
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled =
        total_ > 0 ? static_cast<int>(kWidth * std::min<int64_t>(done, total_) / total_) : kWidth;
    fmt::print(out_, "\r[{}{}] {}/{} {}{}  {:.2f} {}/s  {} {}\x1b[K", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), done, total_, unit_, failed_text, rate, unit_,
               final ? "elapsed" : "ETA", Duration(final ? elapsed : eta));
    if (final) fmt::print(out_, "\n");
  } else {
    fmt::print(out_, "{}: {}/{} {}{}, {:.2f} {}/s, {} {}\n", command_, done, total_, unit_,
               failed_text, rate, unit_, final ? "elapsed" : "ETA",
               Duration(final ? elapsed : eta));
  }
  std::fflush(out_);
}

}  // namespace rocket6::mc
