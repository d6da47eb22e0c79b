// The TSan run's own check (tsan preset, docs/reliability.md): shows that
// ThreadSanitizer, with the instrumented TBB of scripts/build-tbb-tsan.sh,
// both reports a race in a tbb::parallel_for body and stays silent on the
// pattern the campaign runner relies on (a fresh task_arena per run, jobs of
// grain 1 on a simple_partitioner, each job writing its own slot, the caller
// reading the slots after parallel_for returns). A TSan run that could not
// report the first would prove nothing; with Debian's uninstrumented libtbb the
// second is reported as a race inside TBB's inlined scheduler code (its task
// hand-offs are invisible to TSan), which is what the instrumented TBB removes.
//
//   tbb_race_canary race    two workers write one plain variable: TSan reports
//   tbb_race_canary clean   every job writes its own slot: no report
// Exit codes: 0 done, 3 the second worker never joined or a slot is wrong,
// 64 usage; TSan's own exit code (66) on a report.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <set>
#include <thread>
#include <vector>

namespace {

// Bounds the wait for the second worker; far above TBB's wake-up time.
constexpr std::chrono::seconds kJoinTimeout{30};

// Blocks until two callers are running, so they run on two different threads
// at once. The counter is relaxed: TSan sees no happens-before edge through it,
// so the accesses after the rendezvous are ordered only by what TBB provides.
bool BothChunksRunning(std::atomic<int>* arrived) {
  arrived->fetch_add(1, std::memory_order_relaxed);
  const auto deadline = std::chrono::steady_clock::now() + kJoinTimeout;
  while (arrived->load(std::memory_order_relaxed) < 2) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

// race: blocks both chunks until both run, so they run on two threads at once,
// then both add to one plain variable.
int Race() {
  std::atomic<int> arrived{0};
  std::atomic<bool> joined{true};
  long shared_total = 0;
  tbb::task_arena arena(2);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, 2, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          if (!BothChunksRunning(&arrived)) {
            joined.store(false);
            return;
          }
          shared_total += static_cast<long>(range.begin()) + 1;
        },
        tbb::simple_partitioner());
  });
  if (!joined.load()) {
    std::fprintf(stderr, "tbb_race_canary: the second worker never joined within %lld s\n",
                 static_cast<long long>(kJoinTimeout.count()));
    return 3;
  }
  std::printf("tbb_race_canary race: total %ld\n", shared_total);
  return 0;
}

// clean: the campaign runner's pattern, repeated so that TBB reuses its task
// memory across threads and rounds. Each thread's first job of a round waits
// for the other thread, so both threads run jobs in every round.
int Clean() {
  constexpr int kRounds = 50;
  constexpr std::size_t kJobs = 64;
  std::set<std::thread::id> threads_seen;
  long total = 0;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<long> own_slot(kJobs, 0);
    std::vector<std::thread::id> runner(kJobs);
    std::atomic<int> arrived{0};
    std::atomic<bool> joined{true};
    tbb::task_arena arena(2);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, kJobs, 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            thread_local int last_round = -1;
            if (last_round != round) {
              last_round = round;
              if (!BothChunksRunning(&arrived)) joined.store(false);
            }
            for (std::size_t job = range.begin(); job != range.end(); ++job) {
              own_slot[job] = static_cast<long>(round) * static_cast<long>(kJobs) + static_cast<long>(job);
              runner[job] = std::this_thread::get_id();
            }
          },
          tbb::simple_partitioner());
    });
    if (!joined.load()) {
      std::fprintf(stderr, "tbb_race_canary: round %d: the second worker never joined within %lld s\n", round,
                   static_cast<long long>(kJoinTimeout.count()));
      return 3;
    }
    for (std::size_t job = 0; job < kJobs; ++job) {
      total += own_slot[job];
      threads_seen.insert(runner[job]);
    }
  }
  // Every slot written once: the sum of 0 .. kRounds * kJobs - 1.
  const long expected = static_cast<long>(kRounds) * static_cast<long>(kJobs) *
                        (static_cast<long>(kRounds) * static_cast<long>(kJobs) - 1) / 2;
  if (threads_seen.size() != 2 || total != expected) {
    std::fprintf(stderr, "tbb_race_canary: %zu threads, total %ld (expected 2 threads, %ld)\n", threads_seen.size(),
                 total, expected);
    return 3;
  }
  std::printf("tbb_race_canary clean: 2 threads, total %ld\n", total);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "race") == 0) return Race();
  if (argc == 2 && std::strcmp(argv[1], "clean") == 0) return Clean();
  std::fprintf(stderr, "usage: tbb_race_canary race|clean\n");
  return 64;
}
