// Monte Carlo campaigns on MPI ranks (rocket6-mpi): rank 0 owns the campaign directory and
// runs mc::RunCampaign, flying runs on its own threads and handing the others out to the
// other ranks on demand, in small batches; it writes runs.csv in run order as their rows come
// back. The other ranks fly what they are given on their threads. Every run is the same pure
// function of (scenario, master seed, run index) as in one process, so the files are the
// same bytes for any number of ranks and threads.
//
// Only this file and mpi_campaign.cpp see MPI; they form the library rocket6_mc_mpi, built
// when CMake finds MPI. No MPI call waits blocking: each waits by testing and sleeping, so an
// idle rank takes no core from the ranks flying (OpenMPI's blocking calls spin).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mc/campaign.hpp"
#include "mc/commands.hpp"

namespace rocket6::mc {

/// What went wrong on some rank, as every rank learns it: the exit status, and on the one rank
/// that is to print it (the lowest that failed), the message.
struct RankFailure {
  int exit_code = 1;
  bool print_here = false;
  std::string message;
};

/// MPI for the life of the process (MPI_Init_thread, funneled: MPI is called from the main
/// thread only; MPI_Finalize at the end).
class MpiWorld {
 public:
  MpiWorld(int* argc, char*** argv);
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Runs f on every rank, then agrees: when it threw on any rank (core::InputError: exit
  /// status 2, else 1), every rank returns the failure of the lowest rank that failed, to be
  /// printed there only.
  std::optional<RankFailure> Agree(const std::function<void()>& f);

  /// Ends the job at once, every rank, with this exit status (MPI_Abort).
  [[noreturn]] void Abort(int exit_code);

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// The few MPI calls the executors share (this file's and sweep/mpi_sweep.cpp's), none of
/// which waits blocking. `from` and `tag` are MPI's (MPI_ANY_SOURCE, MPI_ANY_TAG).
namespace wire {
inline constexpr auto kPollSleep = std::chrono::microseconds(500);
/// A message from `from` with `tag`, if one is there: its source and bytes.
std::optional<std::pair<int, std::string>> TryReceive(int from, int tag);
void SendInts(const std::vector<int64_t>& v, int to, int tag);
void SendBytes(const std::string& data, int to, int tag);
std::vector<int64_t> Ints(const std::string& data);
/// A barrier of every rank, waited for by testing and sleeping.
void Barrier();
/// Rank 0's barrier at the end: messages with `tag` still in flight to it are read and
/// dropped until every rank has arrived.
void DrainingBarrier(int tag);

void PutInt(std::string& out, int64_t v);
void PutText(std::string& out, const std::string& s);
/// Reads what PutInt and PutText wrote, in order (ROCKET6_CHECK on a message cut short).
class Decoder {
 public:
  explicit Decoder(const std::string& data) : data_(data) {}
  int64_t Int();
  std::string Text();

 private:
  const std::string& data_;
  std::size_t at_ = 0;
};
}  // namespace wire

/// The campaign of `options` on every rank of `world`, each rank flying `options.threads`
/// threads (1 when 0). On rank 0, its result; on the others, none. Failures: before anything
/// is flown (the directory holds another campaign, ...) every rank returns the failure, to be
/// printed by rank 0; later, the rank that fails prints its error and aborts the job (the
/// rows written stay, and --resume completes the campaign).
/// `exit_code(result)` gives the job's exit status from rank 0's result; every rank returns
/// it through `status`.
struct MpiCampaignOutcome {
  std::optional<CampaignResult> result;  ///< rank 0 only
  std::optional<RankFailure> failure;
  int status = 0;
};
MpiCampaignOutcome RunMpiCampaign(MpiWorld& world, const CampaignOptions& options,
                                  const std::function<int(const CampaignResult&)>& exit_code);

/// rocket6-mpi mc: every rank loads `request.scenario` (from `source`, with warnings printed
/// by rank 0) and reads `seed_text` (runner::WholeNumber); a failure on any is printed once, by
/// the lowest failing rank. Then RunMpiCampaign, with rank 0 printing the summary (unless
/// quiet) and the runs that did not complete. Returns every rank's exit status.
int MpiCampaignCommand(MpiWorld& world, CampaignRequest request, runner::Source source,
                       const std::optional<std::string>& seed_text);

}  // namespace rocket6::mc
