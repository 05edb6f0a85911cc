#pragma once
// A sense-reversing barrier for lock-step threads: the DEM step loop (two per step) and the
// fluid's pressure solve (Team::region, one per loop), each a few hundred nanoseconds
// where an OpenMP barrier costs microseconds on this kind of machine.
//
// A waiter whose team-mates last ran on other cores spins (with a pause hint) for at most
// `spinBudget`, then sleeps on the sense word (a futex through std::atomic::wait) until the
// last arrival wakes it. A waiter that shares its core with a team-mate (more threads than
// free cores: ctest -j2, another job, or the scheduler moving a thread onto the core a
// sleeper left) yields instead, so that the team-mate runs at once. A pure spin let a
// waiter burn whole time slices there: a 1.5 s DEM test took 145 s with its two threads on
// one core, and timed out in CI (issue 11, CI at 4e99962). Each thread passes its index,
// under which it notes the core it arrived on.
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <immintrin.h>
#include <memory>
#include <thread>

namespace cfddem {

class SpinBarrier {
 public:
  explicit SpinBarrier(int threads, std::chrono::nanoseconds spinBudget = std::chrono::microseconds(20),
                       std::chrono::nanoseconds yieldBudget = std::chrono::milliseconds(2))
      : threads_(threads),
        spinBudget_(spinBudget),
        yieldBudget_(yieldBudget),
        cpu_(std::make_unique<Slot[]>(static_cast<size_t>(threads > 0 ? threads : 1))),
        waiting_(0),
        sleepers_(0),
        sense_(0) {}
  std::chrono::nanoseconds spinBudget() const { return spinBudget_; }
  /// `localSense` is per thread, starting at 0; `tid` is the thread's index in [0, threads).
  void wait(int& localSense, int tid) {
    if (threads_ <= 1) return;
    localSense = 1 - localSense;
    const int here = sched_getcpu();
    cpu_[tid].cpu.store(here, std::memory_order_relaxed);
    if (waiting_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      waiting_.store(0, std::memory_order_relaxed);
      // seq_cst store, then seq_cst load of the sleepers (Dekker with the sleeper's
      // increment and its load of the sense): either this load sees the sleeper, or the
      // sleeper sees the new sense and does not sleep.
      sense_.store(localSense, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) sense_.notify_all();
      return;
    }
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    // Yielding from the start when a team-mate shares this core, or from the look (every 64
    // pauses, a few microseconds apart) that finds one there; spinning otherwise. Either
    // ends in the sleep once its budget is spent.
    bool yielding = sharesCore(tid, here);
    for (unsigned k = 1;; ++k) {
      if (sense_.load(std::memory_order_acquire) == localSense) return;
      if (yielding) {
        std::this_thread::yield();
        if (Clock::now() - start > yieldBudget_) break;
      } else {
        _mm_pause();
        if ((k & 63u) == 0) {
          if (sharesCore(tid, here)) yielding = true;
          else if (Clock::now() - start > spinBudget_) break;
        }
      }
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    // wait() returns when the value differs from the one given (the old sense), and
    // rechecks it in the kernel, so a release between the load and the sleep is not lost.
    for (int s = sense_.load(std::memory_order_seq_cst); s != localSense; s = sense_.load(std::memory_order_seq_cst))
      sense_.wait(s, std::memory_order_seq_cst);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  struct alignas(64) Slot {
    std::atomic<int> cpu{-1};
  };
  /// Whether a team-mate last arrived on this core (its note of the last round for one that
  /// has not arrived yet in this one).
  bool sharesCore(int tid, int here) const {
    if (here < 0) return false;
    for (int t = 0; t < threads_; ++t)
      if (t != tid && cpu_[t].cpu.load(std::memory_order_relaxed) == here) return true;
    return false;
  }
  const int threads_;
  const std::chrono::nanoseconds spinBudget_, yieldBudget_;
  std::unique_ptr<Slot[]> cpu_;
  alignas(64) std::atomic<int> waiting_;
  std::atomic<int> sleepers_;
  alignas(64) std::atomic<int> sense_;
};

}  // namespace cfddem
