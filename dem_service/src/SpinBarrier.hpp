#pragma once
// A sense-reversing spin barrier for the DEM step loop: two per step, each a few hundred
// nanoseconds where an OpenMP barrier costs microseconds on this kind of machine. Threads
// spin (with a pause hint), so it is meant for teams no larger than the cores.
#include <atomic>
#include <cstdint>
#include <immintrin.h>

namespace cfddem::dem {

class SpinBarrier {
 public:
  explicit SpinBarrier(int threads) : threads_(threads), waiting_(0), sense_(0) {}
  /// `localSense` is per thread, starting at 0.
  void wait(int& localSense) {
    if (threads_ <= 1) return;
    localSense = 1 - localSense;
    if (waiting_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      waiting_.store(0, std::memory_order_relaxed);
      sense_.store(localSense, std::memory_order_release);
    } else {
      while (sense_.load(std::memory_order_acquire) != localSense) _mm_pause();
    }
  }

 private:
  const int threads_;
  alignas(64) std::atomic<int> waiting_;
  alignas(64) std::atomic<int> sense_;
};

}  // namespace cfddem::dem
