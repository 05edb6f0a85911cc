#pragma once
// A sense-reversing barrier for the DEM step loop: two per step, each a few hundred
// nanoseconds where an OpenMP barrier costs microseconds on this kind of machine. A waiter
// spins (with a pause hint) for at most `spinBudget`, then sleeps on the sense word (a futex
// through std::atomic::wait) until the last arrival wakes it. The spin covers the usual wait
// (the imbalance of one step's phases); the sleep keeps a team that shares its cores with
// other work (more threads than free cores: ctest -j2, a fluid service on the same cores)
// from burning each time slice in the spin while the thread it waits for cannot run, which
// made a 1.5 s test take 145 s with both threads on one core (issue 11, CI at 4e99962).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <immintrin.h>

namespace cfddem::dem {

class SpinBarrier {
 public:
  explicit SpinBarrier(int threads, std::chrono::nanoseconds spinBudget = std::chrono::microseconds(20))
      : threads_(threads), spinBudget_(spinBudget), waiting_(0), sleepers_(0), sense_(0) {}
  std::chrono::nanoseconds spinBudget() const { return spinBudget_; }
  /// `localSense` is per thread, starting at 0.
  void wait(int& localSense) {
    if (threads_ <= 1) return;
    localSense = 1 - localSense;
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
    for (unsigned k = 1;; ++k) {
      if (sense_.load(std::memory_order_acquire) == localSense) return;
      _mm_pause();
      // The clock every 64 pauses: a few microseconds between looks on any current core.
      if ((k & 63u) == 0 && Clock::now() - start > spinBudget_) break;
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    // wait() returns when the value differs from the one given (the old sense), and
    // rechecks it in the kernel, so a release between the load and the sleep is not lost.
    for (int s = sense_.load(std::memory_order_seq_cst); s != localSense; s = sense_.load(std::memory_order_seq_cst))
      sense_.wait(s, std::memory_order_seq_cst);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  const int threads_;
  const std::chrono::nanoseconds spinBudget_;
  alignas(64) std::atomic<int> waiting_;
  std::atomic<int> sleepers_;
  alignas(64) std::atomic<int> sense_;
};

}  // namespace cfddem::dem
