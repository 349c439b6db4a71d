// No heap allocation after start-up (issue 8; STYLE.md: "no heap allocation per step"): a
// VehicleSim of the ideal and of the full-error insertion is built and stepped through its first
// second (construction, the first tasks and records may allocate), then every heap allocation
// over the rest of the run to the engine cut-off is counted and must be zero.
//
// This executable replaces the C allocator's entry points (malloc, calloc, realloc and the aligned
// ones) with counting versions that forward to glibc's own (__libc_malloc, ...). Counting at that
// level sees everything operator new sees (libstdc++'s operator new calls malloc) and also what
// bypasses it (Eigen's dynamic matrices, C library calls). It is its own executable so that the
// replacement touches no other test. When an allocation is counted, its call stack is kept (a
// fixed table, no allocation) and the distinct stacks are printed with the failure.
#include <cxxabi.h>
#include <errno.h>
#include <execinfo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/sim_time.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/vehicle_sim.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {

constexpr int kDepth = 32;      // frames kept per stack
constexpr int kMaxStacks = 64;  // distinct stacks kept

struct AllocSite {
  std::array<void*, kDepth> frames{};
  int depth = 0;
  int64_t count = 0;
  std::size_t min_bytes = 0, max_bytes = 0;
};

// The counter's state. Plain globals on purpose: they must exist before the first allocation
// of the program and must not allocate themselves; the test is single-threaded.
bool g_counting = false;
int64_t g_allocations = 0;
AllocSite g_sites[kMaxStacks];
int g_site_count = 0;
thread_local bool t_in_hook = false;

void NoteAllocation(std::size_t bytes) {
  if (!g_counting || t_in_hook) return;
  t_in_hook = true;
  ++g_allocations;
  AllocSite here;
  here.depth = backtrace(here.frames.data(), kDepth);
  bool found = false;
  for (int i = 0; i < g_site_count && !found; ++i) {
    AllocSite& s = g_sites[i];
    if (s.depth == here.depth && s.frames == here.frames) {
      ++s.count;
      s.min_bytes = std::min(s.min_bytes, bytes);
      s.max_bytes = std::max(s.max_bytes, bytes);
      found = true;
    }
  }
  if (!found && g_site_count < kMaxStacks) {
    here.count = 1;
    here.min_bytes = here.max_bytes = bytes;
    g_sites[g_site_count++] = here;
  }
  t_in_hook = false;
}

}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  NoteAllocation(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  NoteAllocation(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  NoteAllocation(size);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  NoteAllocation(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  NoteAllocation(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  NoteAllocation(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace {

// "binary(mangled+0x1f) [0xaddr]" -> "demangled+0x1f" (or the line as it is).
std::string Demangle(const char* line) {
  const char* open = std::strchr(line, '(');
  const char* plus = open != nullptr ? std::strchr(open, '+') : nullptr;
  if (open == nullptr || plus == nullptr || plus == open + 1) return line;
  const std::string mangled(open + 1, plus);
  int status = 0;
  char* name = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && name != nullptr ? std::string(name) : mangled;
  std::free(name);
  const char* close = std::strchr(plus, ')');
  out += std::string(plus, close != nullptr ? close : plus + std::strlen(plus));
  return out;
}

// The distinct stacks that allocated, most frequent first, innermost frames first, down to
// VehicleSim::Step (below it: this test, GoogleTest and main); the counter's own frame and the
// allocator entry point are left out.
std::string SitesReport() {
  std::array<int, kMaxStacks> order{};
  for (int i = 0; i < g_site_count; ++i) order[i] = i;
  std::sort(order.begin(), order.begin() + g_site_count,
            [](int a, int b) { return g_sites[a].count > g_sites[b].count; });
  std::string out;
  for (int n = 0; n < g_site_count; ++n) {
    const AllocSite& s = g_sites[order[n]];
    out += "--- " + std::to_string(s.count) + " allocation(s) of " + std::to_string(s.min_bytes) +
           " to " + std::to_string(s.max_bytes) + " bytes, from:\n";
    char** lines = backtrace_symbols(s.frames.data(), s.depth);
    for (int f = 2; f < s.depth && lines != nullptr; ++f) {
      const std::string frame = Demangle(lines[f]);
      out += "    " + frame + "\n";
      if (frame.find("VehicleSim::Step()") != std::string::npos) break;
    }
    std::free(lines);
  }
  if (g_site_count == kMaxStacks) out += "(more distinct stacks not kept)\n";
  return out;
}

struct CountResult {
  int64_t allocations = 0;
  int64_t steps = 0;
  double end_time_s = 0.0;
  bool inserted = false;
  std::string sites;
};

// Steps `scenario_file` through start_s of flight, then counts the allocations of every step
// to the end of the run.
CountResult CountAfterStartup(const std::string& scenario_file, double start_s) {
  const rocket6::scenario::LoadedScenario loaded =
      rocket6::scenario::LoadScenario(scenario_file, {});
  rocket6::sim::VehicleSim sim(loaded.scenario, nullptr);
  while (!sim.Done() && sim.time() < rocket6::core::SimTime::FromSeconds(start_s)) sim.Step();
  // backtrace() loads the unwinder (and allocates) on its first call: do that outside.
  void* warm[4];
  backtrace(warm, 4);
  g_allocations = 0;
  g_site_count = 0;
  const int64_t steps0 = sim.steps();
  g_counting = true;
  while (!sim.Done()) sim.Step();
  g_counting = false;
  CountResult r;
  r.allocations = g_allocations;
  r.steps = sim.steps() - steps0;
  r.end_time_s = sim.time().Seconds();
  r.inserted = sim.insertion().has_value();
  r.sites = SitesReport();
  return r;
}

TEST(NoAlloc, IdealInsertionAfterStartup) {
  const CountResult r =
      CountAfterStartup(ROCKET6_SOURCE_DIR "/scenarios/slv_insertion_ideal.yaml", 1.0);
  ASSERT_TRUE(r.inserted) << "the run must reach the engine cut-off";
  EXPECT_EQ(r.allocations, 0) << "heap allocations over " << r.steps << " steps from 1 s to "
                              << r.end_time_s << " s; distinct call stacks:\n"
                              << r.sites;
}

TEST(NoAlloc, FullErrorInsertionAfterStartup) {
  const CountResult r = CountAfterStartup(ROCKET6_SOURCE_DIR "/scenarios/slv_insertion.yaml", 1.0);
  ASSERT_TRUE(r.inserted) << "the run must reach the engine cut-off";
  EXPECT_EQ(r.allocations, 0) << "heap allocations over " << r.steps << " steps from 1 s to "
                              << r.end_time_s << " s; distinct call stacks:\n"
                              << r.sites;
}

// NESC case 17: the three DAVE-ML files evaluated four times a step, through both burns, the
// coast and the staging, without an allocation.
TEST(NoAlloc, DaveMlRocketAfterStartup) {
  const CountResult r =
      CountAfterStartup(ROCKET6_SOURCE_DIR "/scenarios/nesc/atmos_17_two_stage_rocket.yaml", 1.0);
  EXPECT_DOUBLE_EQ(r.end_time_s, 200.0);
  EXPECT_EQ(r.allocations, 0) << "heap allocations over " << r.steps << " steps from 1 s to "
                              << r.end_time_s << " s; distinct call stacks:\n"
                              << r.sites;
}

// The counter itself: it must see a plain new, or a pass above would prove nothing.
TEST(NoAlloc, CounterSeesAllocations) {
  g_allocations = 0;
  g_site_count = 0;
  g_counting = true;
  // volatile: the pointer escapes, so the compiler may not elide the new/delete pair.
  std::array<double, 64>* volatile p = new std::array<double, 64>;
  g_counting = false;
  delete p;
  EXPECT_EQ(g_allocations, 1);
}

}  // namespace
