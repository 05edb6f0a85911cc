// The lock-step barrier of the DEM step loop and the fluid's pressure solve
// (common/include/cfddem/common/SpinBarrier.hpp): no thread leaves a round before every
// thread has arrived, on the spinning, sleeping and yielding paths, and a team
// larger than its free cores still gets through (at 4e99962 it spun through every time
// slice: a 1.5 s DEM test took 145 s with its two threads on one core, and timed out in CI).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "cfddem/common/SpinBarrier.hpp"

using cfddem::SpinBarrier;

namespace {
// Each round, every thread adds one to the round's count, waits, and checks that the count
// is the team size: a thread released early would see fewer. A second wait keeps the next
// round's additions after every check of this one. Returns the number of wrong counts seen.
int runRounds(int threads, int rounds, std::chrono::nanoseconds budget, bool oneCore,
              std::chrono::nanoseconds yieldBudget = std::chrono::milliseconds(2)) {
  SpinBarrier barrier(threads, budget, yieldBudget);
  std::vector<std::atomic<int>> count(static_cast<size_t>(rounds));
  for (auto& c : count) c.store(0);
  std::atomic<int> wrong{0};
  int cpu = -1;
  if (oneCore) {
    cpu_set_t mine;
    CPU_ZERO(&mine);
    if (sched_getaffinity(0, sizeof mine, &mine) == 0)
      for (int c = 0; c < CPU_SETSIZE && cpu < 0; ++c)
        if (CPU_ISSET(c, &mine)) cpu = c;
  }
  std::vector<std::thread> team;
  for (int t = 0; t < threads; ++t)
    team.emplace_back([&, t] {
      if (cpu >= 0) {
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        pthread_setaffinity_np(pthread_self(), sizeof one, &one);
      }
      int sense = 0;
      for (int r = 0; r < rounds; ++r) {
        count[static_cast<size_t>(r)].fetch_add(1, std::memory_order_relaxed);
        barrier.wait(sense, t);
        if (count[static_cast<size_t>(r)].load(std::memory_order_relaxed) != threads) wrong.fetch_add(1);
        barrier.wait(sense, t);
      }
    });
  for (auto& t : team) t.join();
  return wrong.load();
}
}  // namespace

TEST(SpinBarrier, NoThreadLeavesBeforeAllArriveWhenSpinning) {
  // Two threads (this machine's cores) and the default budget: most waits end in the spin.
  EXPECT_EQ(runRounds(2, 20000, SpinBarrier(1).spinBudget(), false), 0);
}

TEST(SpinBarrier, NoThreadLeavesBeforeAllArriveWhenEveryWaitSleeps) {
  // A zero budget: every waiter goes to sleep on the sense word at its first look.
  // A zero yield budget too: a waiter that shares its core with a team-mate sleeps as well.
  EXPECT_EQ(runRounds(2, 5000, std::chrono::nanoseconds(0), false, std::chrono::nanoseconds(0)), 0);
  EXPECT_EQ(runRounds(4, 2000, std::chrono::nanoseconds(0), false, std::chrono::nanoseconds(0)), 0);
}

TEST(SpinBarrier, AFourThreadTeamOnOneCoreGetsThrough) {
  // Four threads pinned to one core, 2 x 5000 rounds with the default budgets (the yielding
  // path). A pure spin barrier lets each waiter spin out its time slice (milliseconds) while
  // the thread it waits for cannot run: hours for this loop, far past the test's timeout.
  EXPECT_EQ(runRounds(4, 5000, SpinBarrier(1).spinBudget(), true), 0);
  // No yielding either: every waiter sleeps at once, and the last arrival wakes them.
  EXPECT_EQ(runRounds(4, 2000, std::chrono::nanoseconds(0), true, std::chrono::nanoseconds(0)), 0);
}
