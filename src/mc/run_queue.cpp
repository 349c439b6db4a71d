#include "mc/run_queue.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rocket6::mc {

RunQueue::RunQueue(RunRange runs, int64_t window)
    : runs_(runs), window_(window), next_(runs.begin), written_(runs.begin) {
  ROCKET6_CHECK(window >= 1);
}

RunRange RunQueue::TakeLocked(int64_t n) {
  const int64_t limit = std::min(runs_.end, written_ + window_);
  const int64_t count = std::max<int64_t>(0, std::min(n, limit - next_));
  const RunRange r{next_, next_ + count};
  next_ += count;
  return r;
}

RunRange RunQueue::Take(int64_t n) {
  std::unique_lock lock(mu_);
  work_cv_.wait(lock, [&] { return stopped_ || next_ >= runs_.end || next_ < written_ + window_; });
  if (stopped_) return {next_, next_};
  return TakeLocked(n);
}

RunRange RunQueue::TryTake(int64_t n) {
  std::lock_guard lock(mu_);
  if (stopped_) return {next_, next_};
  return TakeLocked(n);
}

bool RunQueue::exhausted() const {
  std::lock_guard lock(mu_);
  return next_ >= runs_.end;
}

void RunQueue::Deliver(int64_t run, std::string row, bool completed) {
  {
    std::lock_guard lock(mu_);
    ROCKET6_CHECK(run >= written_ && run < next_);
    ready_.emplace(run, std::make_pair(std::move(row), completed));
  }
  ready_cv_.notify_one();
}

RowBatch RunQueue::TakeReady(std::chrono::milliseconds timeout) {
  RowBatch batch;
  std::unique_lock lock(mu_);
  ready_cv_.wait_for(lock, timeout,
                     [&] { return !ready_.empty() && ready_.begin()->first == written_; });
  while (!ready_.empty() && ready_.begin()->first == written_) {
    auto node = ready_.extract(ready_.begin());
    batch.text += node.mapped().first;
    batch.text += '\n';
    ++batch.rows;
    batch.not_completed += node.mapped().second ? 0 : 1;
    ++written_;
  }
  if (batch.rows > 0) work_cv_.notify_all();  // the window moved
  return batch;
}

int64_t RunQueue::waiting() const {
  std::lock_guard lock(mu_);
  return static_cast<int64_t>(ready_.size());
}

bool RunQueue::finished() const {
  std::lock_guard lock(mu_);
  return written_ >= runs_.end;
}

void RunQueue::Stop() {
  {
    std::lock_guard lock(mu_);
    stopped_ = true;
  }
  work_cv_.notify_all();
}

}  // namespace rocket6::mc
