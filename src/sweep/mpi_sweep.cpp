#include "sweep/mpi_sweep.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "output/plot.hpp"
#include "output/run_record.hpp"

namespace rocket6::sweep {
namespace {

using namespace mc::wire;

// Messages between rank 0 (the coordinator) and the workers (every other rank).
enum Tag : int {
  kTagGo = 11,      // 0 -> worker: int64 status; 0 go, else the job's exit status (no points)
  kTagWork = 12,    // worker -> 0: how many more points it wants, then its rows (point, row)
  kTagAssign = 13,  // 0 -> worker: int64 point to fly; empty: there are no more
  kTagFinish = 14,  // 0 -> worker: int64 exit status; the sweep is over
};

// Rank 0's side: the other ranks as RunSweep's RemotePoints.
class Coordinator : public RemotePoints {
 public:
  explicit Coordinator(int size)
      : size_(size),
        want_(static_cast<std::size_t>(size), 0),
        told_no_more_(static_cast<std::size_t>(size), false) {}

  bool started() const { return started_; }
  void Start() {
    if (started_) return;
    for (int r = 1; r < size_; ++r) SendInts({0}, r, kTagGo);
    started_ = true;
  }

  std::vector<std::pair<int64_t, std::string>> Poll(
      const std::function<std::optional<int64_t>()>& take) override {
    Start();
    std::vector<std::pair<int64_t, std::string>> rows;
    while (auto msg = TryReceive(MPI_ANY_SOURCE, kTagWork)) {
      Decoder d(msg->second);
      want_[static_cast<std::size_t>(msg->first)] += d.Int();
      for (int64_t i = 0, n = d.Int(); i < n; ++i) {
        const int64_t k = d.Int();
        rows.emplace_back(k, d.Text());
      }
    }
    for (int r = 1; r < size_; ++r) {
      const auto i = static_cast<std::size_t>(r);
      for (; want_[i] > 0 && !told_no_more_[i]; --want_[i]) {
        const std::optional<int64_t> k = take();
        if (!k) {
          SendInts({}, r, kTagAssign);
          told_no_more_[i] = true;
          break;
        }
        SendInts({*k}, r, kTagAssign);
      }
    }
    return rows;
  }

  int ranks() const override { return size_; }

 private:
  int size_;
  std::vector<int64_t> want_;  ///< points each rank asked for and has not been given
  std::vector<bool> told_no_more_;
  bool started_ = false;
};

// Every other rank: flies the points rank 0 hands it on `threads` threads, holding one more
// than it has threads, and sends each row back as soon as it is known. Returns the job's exit
// status, as rank 0 sends it at the end.
int Work(const SweepSpec& spec, int threads) {
  std::optional<std::pair<int, std::string>> go;
  while (!(go = TryReceive(0, kTagGo))) std::this_thread::sleep_for(kPollSleep);
  if (const int64_t status = Ints(go->second).at(0); status != 0) return static_cast<int>(status);

  std::mutex mu;
  std::condition_variable cv;
  std::deque<int64_t> queued;
  std::vector<std::pair<int64_t, std::string>> outbox;
  std::exception_ptr failure;
  int64_t in_flight = 0;
  bool stop = false;
  const auto worker = [&] {
    std::unique_lock lock(mu);
    while (true) {
      cv.wait(lock, [&] { return stop || !queued.empty(); });
      if (stop) return;
      const int64_t k = queued.front();
      queued.pop_front();
      ++in_flight;
      lock.unlock();
      std::string row;
      try {
        row = PointRow(spec, k, nullptr);
      } catch (...) {
        lock.lock();
        failure = std::current_exception();
        return;
      }
      lock.lock();
      --in_flight;
      outbox.emplace_back(k, std::move(row));
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  const auto join = [&] {
    {
      std::lock_guard lock(mu);
      stop = true;
    }
    cv.notify_all();
    for (auto& t : pool) t.join();
  };

  const int64_t capacity = threads + 1;
  int64_t asked = 0;
  bool no_more = false;
  int status = 0;
  while (true) {
    bool busy = false;
    while (auto msg = TryReceive(0, kTagAssign)) {
      busy = true;
      const std::vector<int64_t> v = Ints(msg->second);
      std::lock_guard lock(mu);
      if (v.empty()) {
        no_more = true;
        asked = 0;
      } else {
        queued.push_back(v[0]);
        --asked;
      }
      cv.notify_one();
    }
    if (auto msg = TryReceive(0, kTagFinish)) {
      status = static_cast<int>(Ints(msg->second).at(0));
      break;
    }
    std::vector<std::pair<int64_t, std::string>> rows;
    int64_t want = 0;
    std::exception_ptr failed;
    {
      std::lock_guard lock(mu);
      failed = failure;
      const int64_t held = static_cast<int64_t>(queued.size()) + in_flight + asked;
      if (!no_more) want = std::max<int64_t>(0, capacity - held);
      rows.swap(outbox);
    }
    if (failed) {
      join();
      std::rethrow_exception(failed);
    }
    if (want > 0 || !rows.empty()) {
      std::string msg;
      PutInt(msg, want);
      PutInt(msg, static_cast<int64_t>(rows.size()));
      for (const auto& [k, row] : rows) {
        PutInt(msg, k);
        PutText(msg, row);
      }
      SendBytes(msg, 0, kTagWork);
      asked += want;
      busy = true;
    }
    if (!busy) std::this_thread::sleep_for(kPollSleep);
  }
  join();
  return status;
}

}  // namespace

int MpiSweepCommand(mc::MpiWorld& world, SweepRequest request) {
  const bool rank0 = world.rank() == 0;
  if (!rank0) request.source.on_warning = {};
  SweepOptions o;
  const auto report = [](const mc::RankFailure& f) {
    if (f.print_here) fmt::print(stderr, "rocket6: error: {}\n", runner::OneLine(f.message));
    return f.exit_code;
  };
  if (const auto failure = world.Agree([&] { o = OptionsOf(request); })) return report(*failure);
  if (o.threads <= 0) o.threads = 1;
  if (!rank0) {
    int status = 1;
    try {
      status = Work(o.spec, o.threads);
    } catch (const std::exception& e) {
      fmt::print(stderr, "rocket6: error: rank {}: {}\n", world.rank(), e.what());
      world.Abort(1);
    }
    Barrier();
    return status;
  }
  Coordinator coordinator(world.size());
  o.remote = &coordinator;
  SweepResult result;
  try {
    result = RunSweep(o);
  } catch (const std::exception& e) {
    const int status = output::ExitStatusOfError(e);
    if (coordinator.started()) {
      // Points are out on the other ranks: end the job (the rows written stay; --resume).
      fmt::print(stderr, "rocket6: error: {}\n", runner::OneLine(e.what()));
      world.Abort(status);
    }
    // Nothing handed out yet: the other ranks leave with the same status, without a word.
    for (int r = 1; r < world.size(); ++r) SendInts({status}, r, kTagGo);
    Barrier();
    return report({status, true, e.what()});
  }
  coordinator.Start();  // a sweep with nothing left to fly never polled
  for (int r = 1; r < world.size(); ++r) SendInts({0}, r, kTagFinish);
  DrainingBarrier(kTagWork);
  PrintSweepLine(request, result, world.size());
  return output::Plot(o.out_dir, request.plot_script);
}

}  // namespace rocket6::sweep
