#include "mc/mpi_campaign.hpp"

#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "output/run_record.hpp"
#include "runner/runner.hpp"

namespace rocket6::mc {
namespace fs = std::filesystem;
namespace {
// Waits for a request by testing it, sleeping in between.
void WaitPolitely(MPI_Request& request) {
  int done = 0;
  while (true) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done != 0) return;
    std::this_thread::sleep_for(wire::kPollSleep);
  }
}
}  // namespace

namespace wire {
void SendInts(const std::vector<int64_t>& v, int to, int tag) {
  MPI_Send(v.data(), static_cast<int>(v.size()), MPI_INT64_T, to, tag, MPI_COMM_WORLD);
}

void SendBytes(const std::string& data, int to, int tag) {
  MPI_Send(data.data(), static_cast<int>(data.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::optional<std::pair<int, std::string>> TryReceive(int from, int tag) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
  if (flag == 0) return std::nullopt;
  int bytes = 0;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  std::string data(static_cast<std::size_t>(bytes), '\0');
  MPI_Recv(data.data(), bytes, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return std::make_pair(status.MPI_SOURCE, std::move(data));
}

std::vector<int64_t> Ints(const std::string& data) {
  std::vector<int64_t> v(data.size() / sizeof(int64_t));
  std::memcpy(v.data(), data.data(), v.size() * sizeof(int64_t));
  return v;
}

void Barrier() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  WaitPolitely(request);
}

void DrainingBarrier(int tag) {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  int done = 0;
  while (done == 0) {
    while (TryReceive(MPI_ANY_SOURCE, tag)) {
    }
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done == 0) std::this_thread::sleep_for(kPollSleep);
  }
  while (TryReceive(MPI_ANY_SOURCE, tag)) {
  }
}

void PutInt(std::string& out, int64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }
void PutText(std::string& out, const std::string& s) {
  PutInt(out, static_cast<int64_t>(s.size()));
  out += s;
}

int64_t Decoder::Int() {
  ROCKET6_CHECK(at_ + 8 <= data_.size());
  int64_t v = 0;
  std::memcpy(&v, data_.data() + at_, 8);
  at_ += 8;
  return v;
}

std::string Decoder::Text() {
  const auto n = static_cast<std::size_t>(Int());
  ROCKET6_CHECK(at_ + n <= data_.size());
  std::string s = data_.substr(at_, n);
  at_ += n;
  return s;
}
}  // namespace wire

namespace {

// Messages between rank 0 (the coordinator) and the workers (every other rank).
enum Tag : int {
  kTagGo = 1,      // 0 -> worker: int64 status; 0 go, else the job's exit status (no runs)
  kTagWork = 2,    // worker -> 0: finished rows and how many more runs it wants
  kTagAssign = 3,  // 0 -> worker: int64 [begin, end): runs to fly; empty: there are no more
  kTagFinish = 4,  // 0 -> worker: int64 exit status; the campaign is over
};

using namespace wire;

// A worker's message: how many runs it wants, then its finished runs, each (run, completed,
// row, trace): the trace is the trajectory text of a run kept in traces/, else empty.
struct FinishedRun {
  int64_t run = 0;
  bool completed = false;
  std::string row;
  std::string trace;
};

std::string EncodeWork(int64_t want, const std::vector<FinishedRun>& runs) {
  std::string out;
  PutInt(out, want);
  PutInt(out, static_cast<int64_t>(runs.size()));
  for (const auto& r : runs) {
    PutInt(out, r.run);
    PutInt(out, r.completed ? 1 : 0);
    PutText(out, r.row);
    PutText(out, r.trace);
  }
  return out;
}

std::string TraceFile(const std::string& dir, int64_t k) {
  return (fs::path(dir) / "traces" / fmt::format("run_{}.csv", k)).string();
}

// Rank 0's side: the other ranks as RemoteWorkers of its campaign.
class Coordinator : public RemoteWorkers {
 public:
  Coordinator(int size, int threads_per_rank, std::string dir)
      : size_(size),
        threads_(threads_per_rank),
        dir_(std::move(dir)),
        want_(static_cast<std::size_t>(size), 0),
        told_no_more_(static_cast<std::size_t>(size), false) {}

  bool started() const { return started_; }

  bool Poll(RunQueue& queue) override {
    bool busy = false;
    if (!started_) {
      for (int r = 1; r < size_; ++r) SendInts({0}, r, kTagGo);
      started_ = true;
    }
    while (auto msg = TryReceive(MPI_ANY_SOURCE, kTagWork)) {
      busy = true;
      Decoder d(msg->second);
      want_[static_cast<std::size_t>(msg->first)] += d.Int();
      const int64_t n = d.Int();
      for (int64_t i = 0; i < n; ++i) {
        const int64_t run = d.Int();
        const bool completed = d.Int() != 0;
        std::string row = d.Text();
        const std::string trace = d.Text();
        if (!trace.empty()) config::WriteFileAtomically(TraceFile(dir_, run), trace);
        queue.Deliver(run, std::move(row), completed);
      }
    }
    // Each rank asks for a few runs at a time (Work), so that the last runs spread over the
    // ranks rather than queue up on one.
    for (int r = 1; r < size_; ++r) {
      auto& want = want_[static_cast<std::size_t>(r)];
      if (want <= 0 || told_no_more_[static_cast<std::size_t>(r)]) continue;
      const RunRange got = queue.TryTake(want);
      if (!got.empty()) {
        SendInts({got.begin, got.end}, r, kTagAssign);
        want -= got.size();
        busy = true;
      } else if (queue.exhausted()) {
        SendInts({0, 0}, r, kTagAssign);
        told_no_more_[static_cast<std::size_t>(r)] = true;
        want = 0;
        busy = true;
      }
    }
    return busy;
  }

  int remote_threads() const override { return (size_ - 1) * threads_; }
  int ranks() const override { return size_; }

 private:
  int size_;
  int threads_;
  std::string dir_;
  std::vector<int64_t> want_;  ///< runs each rank asked for and has not been given
  std::vector<bool> told_no_more_;
  bool started_ = false;
};

// Every other rank: flies the runs rank 0 hands it on `threads` threads and sends their rows
// back. Returns the job's exit status, as rank 0 sends it at the end.
int Work(const CampaignOptions& opt, int threads, int rank) {
  // Go, or the campaign did not start (the status to exit with).
  std::optional<std::pair<int, std::string>> go;
  while (!(go = TryReceive(0, kTagGo))) std::this_thread::sleep_for(kPollSleep);
  if (const int64_t status = Ints(go->second).at(0); status != 0) return static_cast<int>(status);

  const CampaignSpec& spec = opt.spec;
  std::vector<std::string> keys;
  for (const auto& d : spec.scenario->nominal().dispersed) keys.push_back(d.key);
  // Traces are written here, then sent: rank 0 alone writes into the campaign directory.
  const fs::path scratch =
      fs::temp_directory_path() / fmt::format("rocket6-mpi-{}-rank{}", ::getpid(), rank);
  fs::create_directories(scratch);

  std::mutex mu;
  std::condition_variable cv;
  std::deque<int64_t> queued;
  std::vector<FinishedRun> outbox;
  int64_t in_flight = 0;
  bool no_more = false;
  bool stop = false;
  const auto worker = [&] {
    std::unique_lock lock(mu);
    while (true) {
      cv.wait(lock, [&] { return stop || !queued.empty() || no_more; });
      if (stop || queued.empty()) return;
      const int64_t k = queued.front();
      queued.pop_front();
      ++in_flight;
      lock.unlock();
      const std::string trace =
          k < opt.trace_runs ? (scratch / fmt::format("run_{}.csv", k)).string() : "";
      const output::RunRecord rec =
          runner::FlyCampaignRun(*spec.scenario, spec.master_seed, k, trace);
      FinishedRun f{k, rec.outcome == output::RunOutcome::kCompleted, RunTableRow(rec, keys), ""};
      if (!trace.empty() && fs::exists(trace)) {
        std::ifstream in(trace, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        f.trace = ss.str();
        fs::remove(trace);
      }
      lock.lock();
      --in_flight;
      outbox.push_back(std::move(f));
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);

  // Runs held here (queued, flying, asked for): up to two per thread and two more, asked for
  // when half of them are done or the queue ran dry; rows go back at once when runs are
  // being asked for, else within a few milliseconds, several to a message.
  const int64_t capacity = 2 * static_cast<int64_t>(threads) + 2;
  int64_t asked = 0;
  int status = 0;
  auto last_send = std::chrono::steady_clock::now();
  while (true) {
    bool busy = false;
    while (auto msg = TryReceive(0, MPI_ANY_TAG)) {
      busy = true;
      const std::vector<int64_t> v = Ints(msg->second);
      if (v.size() == 1) {  // finish
        status = static_cast<int>(v[0]);
        std::lock_guard lock(mu);
        stop = true;
        cv.notify_all();
        break;
      }
      std::lock_guard lock(mu);
      if (v[0] == v[1]) {
        no_more = true;
        asked = 0;
      } else {
        for (int64_t k = v[0]; k < v[1]; ++k) queued.push_back(k);
        asked -= v[1] - v[0];
      }
      cv.notify_all();
    }
    std::vector<FinishedRun> rows;
    int64_t want = 0;
    bool starving = false;
    {
      std::lock_guard lock(mu);
      if (stop) break;
      const int64_t held = static_cast<int64_t>(queued.size()) + in_flight + asked;
      starving = queued.empty();
      if (!no_more) want = capacity - held;
      const bool ask = want >= (capacity + 1) / 2 || (starving && want > 0);
      if (!ask) want = 0;
      const auto now = std::chrono::steady_clock::now();
      if (!outbox.empty() &&
          (ask || now - last_send > std::chrono::milliseconds(5) || (no_more && queued.empty()))) {
        rows.swap(outbox);
      }
    }
    if (want > 0 || !rows.empty()) {
      const std::string msg = EncodeWork(want, rows);
      MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kTagWork, MPI_COMM_WORLD);
      asked += want;
      last_send = std::chrono::steady_clock::now();
      busy = true;
    }
    if (!busy) std::this_thread::sleep_for(kPollSleep);
  }
  for (auto& t : pool) t.join();
  std::error_code ec;
  fs::remove_all(scratch, ec);
  return status;
}

}  // namespace

MpiWorld::MpiWorld(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    throw std::runtime_error("the MPI library does not allow threads (MPI_THREAD_FUNNELED)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

void MpiWorld::Abort(int exit_code) {
  std::fflush(nullptr);
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

std::optional<RankFailure> MpiWorld::Agree(const std::function<void()>& f) {
  RankFailure mine;
  bool failed = false;
  try {
    f();
  } catch (const std::exception& e) {
    failed = true;
    mine = {output::ExitStatusOfError(e), false, e.what()};
  }
  // The lowest rank that failed, and its exit status.
  int64_t lowest = failed ? rank_ : size_;
  MPI_Request request;
  MPI_Iallreduce(MPI_IN_PLACE, &lowest, 1, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD, &request);
  WaitPolitely(request);
  if (lowest == size_) return std::nullopt;
  int64_t code = mine.exit_code;
  MPI_Ibcast(&code, 1, MPI_INT64_T, static_cast<int>(lowest), MPI_COMM_WORLD, &request);
  WaitPolitely(request);
  RankFailure out;
  out.exit_code = static_cast<int>(code);
  out.print_here = lowest == rank_;
  if (out.print_here) out.message = mine.message;
  return out;
}

MpiCampaignOutcome RunMpiCampaign(MpiWorld& world, const CampaignOptions& options,
                                  const std::function<int(const CampaignResult&)>& exit_code) {
  MpiCampaignOutcome out;
  const int threads = options.threads > 0 ? options.threads : 1;
  if (world.rank() != 0) {
    try {
      out.status = Work(options, threads, world.rank());
    } catch (const std::exception& e) {
      fmt::print(stderr, "rocket6: error: rank {}: {}\n", world.rank(), e.what());
      world.Abort(1);
    }
    Barrier();
    return out;
  }
  Coordinator coordinator(world.size(), threads, options.out_dir);
  CampaignOptions opt = options;
  opt.threads = threads;
  opt.remote = &coordinator;
  try {
    out.result = RunCampaign(opt);
    out.status = exit_code(*out.result);
  } catch (const std::exception& e) {
    out.failure = RankFailure{output::ExitStatusOfError(e), true, e.what()};
    if (coordinator.started()) {
      // Runs are out on the other ranks: end the job (what is written stays; --resume).
      fmt::print(stderr, "rocket6: error: {}\n", e.what());
      world.Abort(out.failure->exit_code);
    }
    // Nothing flown yet: the other ranks leave with the same status, without a word.
    out.status = out.failure->exit_code;
    for (int r = 1; r < world.size(); ++r) SendInts({out.status}, r, kTagGo);
    Barrier();
    return out;
  }
  // A campaign with nothing left to fly never polled: the others wait for their go.
  if (!coordinator.started()) {
    for (int r = 1; r < world.size(); ++r) SendInts({0}, r, kTagGo);
  }
  for (int r = 1; r < world.size(); ++r) SendInts({out.status}, r, kTagFinish);
  // Rows or requests still in flight to rank 0 are read and dropped before the barrier ends.
  DrainingBarrier(kTagWork);
  return out;
}

int MpiCampaignCommand(MpiWorld& world, CampaignRequest request, runner::Source source,
                       const std::optional<std::string>& seed_text) {
  const bool rank0 = world.rank() == 0;
  if (!rank0) source.on_warning = {};
  std::optional<runner::Loaded> loaded;
  CampaignOptions c;
  const auto failure = world.Agree([&] {
    loaded.emplace(runner::Load(source));
    if (seed_text) {
      request.seed =
          runner::WholeNumber("--seed", *seed_text, std::numeric_limits<uint64_t>::max());
    }
    c = CampaignOptionsOf(request, *loaded);
  });
  const auto report = [](const RankFailure& f) {
    if (f.print_here) fmt::print(stderr, "rocket6: error: {}\n", runner::OneLine(f.message));
    return f.exit_code;
  };
  if (failure) return report(*failure);
  const auto outcome = RunMpiCampaign(world, c, [](const CampaignResult& r) {
    return output::ExitStatusOfCampaign(r.statistics["failed"].get<int64_t>());
  });
  if (outcome.failure) return report(*outcome.failure);
  if (outcome.result) {
    if (!request.quiet) PrintCampaignSummary(stdout, c.spec, *outcome.result, c.out_dir);
    CampaignStatus(*outcome.result);
  }
  return outcome.status;
}

}  // namespace rocket6::mc
