#pragma once
// The fluid's threads (fluid.solver.threads): OpenMP loops over fixed work chunks (grid
// planes, slabs of planes, index ranges), each thread a contiguous share sized by its
// measured speed (so a slower core does not hold the others up, and a thread keeps the
// same planes, and their cache lines, from one loop to the next). A chunk's arithmetic does
// not depend on the thread that runs it, and sums are added chunk by chunk in chunk order,
// so a run gives the same bits for every thread count (1 included) and every share.
//
// region() runs a sequence of such loops in one OpenMP region: each loop then ends in one
// barrier (SpinBarrier, a few hundred nanoseconds) instead of a fork and a join (about
// 3 us here). The pressure solve runs in one (PressureSolver::solve).
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "cfddem/common/SpinBarrier.hpp"

namespace cfddem::fluid {

/// sum_{c in [lo, hi)} term(c) in eight interleaved partial sums combined in a fixed order
/// (the same bits for any thread count; the chain of additions no longer bounds the loop).
template <class Term>
inline double laneSum(size_t lo, size_t hi, Term&& term) {
  constexpr int kLanes = 8;
  double acc[kLanes] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t c = lo;
  for (; c + kLanes <= hi; c += kLanes)
    for (int l = 0; l < kLanes; ++l) acc[l] += term(c + static_cast<size_t>(l));
  for (int l = 0; c < hi; ++c, ++l) acc[l] += term(c);
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

/// Two such sums at once: {sum a(c), sum b(c)}.
template <class TermA, class TermB>
inline std::array<double, 2> laneSum2(size_t lo, size_t hi, TermA&& a, TermB&& b) {
  constexpr int kLanes = 8;
  double s[kLanes] = {0, 0, 0, 0, 0, 0, 0, 0}, t[kLanes] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t c = lo;
  for (; c + kLanes <= hi; c += kLanes)
    for (int l = 0; l < kLanes; ++l) {
      s[l] += a(c + static_cast<size_t>(l));
      t[l] += b(c + static_cast<size_t>(l));
    }
  for (int l = 0; c < hi; ++c, ++l) {
    s[l] += a(c);
    t[l] += b(c);
  }
  auto combine = [](const double* v) { return ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7])); };
  return {combine(s), combine(t)};
}

class Team {
 public:
  static constexpr int kMaxThreads = 256;  // the config's limit (orchestrator/config/SetupFields.hpp)
  Team() = default;
  // A copy (of a solver) takes the thread count and the learned shares; its region state
  // (barrier, lanes, sum buffers) starts afresh.
  Team(const Team& o) : threads_(o.threads_), rate_(o.rate_) {}
  Team& operator=(const Team& o) {
    if (this != &o) {
      threads_ = o.threads_;
      rate_ = o.rate_;
    }
    return *this;
  }
  void setThreads(int n) {
    threads_ = std::clamp(n, 1, kMaxThreads);
    rate_.assign(static_cast<size_t>(threads_), 1.0);
  }
  int threads() const { return threads_; }

  /// body(c) for every chunk c in [0, n). serialOnly: the loop is too small to share.
  template <class Body>
  void each(int n, Body&& body, bool serialOnly = false) const {
    if (inRegion_) {
      regionEach(n, body, serialOnly);
      return;
    }
    // Inside another parallel region (a caller's; nested regions are inactive) the loop
    // would get a team of one thread and run only the first share: it runs serially instead.
    const int nt = serialOnly || omp_in_parallel() ? 1 : std::min(threads_, n);
    if (nt <= 1) {
      for (int c = 0; c < n; ++c) body(c);
      return;
    }
    // Thread t takes the contiguous chunks [bound[t], bound[t+1]): the same planes from one
    // loop to the next (their data stay in that core's cache), in shares that follow the
    // measured speed of each thread (the two vCPUs of these machines differ by up to 40 %).
    int bound[kMaxThreads + 1];
    bounds(n, nt, bound);
    double busy[kMaxThreads];
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      const auto t0 = std::chrono::steady_clock::now();
      for (int c = bound[t]; c < bound[t + 1]; ++c) body(c);
      busy[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    learn(nt, bound, busy);
  }

  /// body(lo, hi) over [0, n) in chunks of `chunk` indices.
  template <class Body>
  void range(size_t n, size_t chunk, Body&& body) const {
    const int nc = chunks(n, chunk);
    each(nc, [&](int c) { body(c * chunk, std::min(n, (c + 1) * chunk)); });
  }

  /// K sums over [0, n): body(lo, hi) returns its chunk's K totals (std::array<double, K>),
  /// which are added in chunk order.
  template <int K, class Body>
  std::array<double, K> rangeSum(size_t n, size_t chunk, Body&& body) const {
    const int nc = chunks(n, chunk);
    return eachSum<K>(nc, [&](int c) { return body(c * chunk, std::min(n, (c + 1) * chunk)); });
  }

  /// The same over chunks c in [0, n): body(c) returns the chunk's K totals.
  template <int K, class Body>
  std::array<double, K> eachSum(int n, Body&& body) const {
    // Inside a region, one of two buffers sized beforehand (alternately: a thread can start
    // the next sum while another still adds up this one, but not the one after, which comes
    // after that thread's barrier); the body is called from one place only (a second call
    // site made gcc compile the momentum's Jacobi pass 25 % slower).
    const bool shared = inRegion_ && lanes_[thread()].serial == 0;
    std::vector<double>& part = shared ? rpartial_[lanes_[thread()].parity++ & 1u] : partial_;
    if (!shared) {
      part.resize(static_cast<size_t>(n) * K);
    } else if (static_cast<size_t>(n) * K > part.size()) {
      std::fprintf(stderr, "Team::region: a sum of %d x %d values exceeds the region's %zu slots\n", n, K,
                   part.size());
      std::abort();  // a caller's sizing error, not an input's
    }
    each(n, [&](int c) {
      const std::array<double, K> v = body(c);
      for (int q = 0; q < K; ++q) part[static_cast<size_t>(c) * K + q] = v[q];
    });
    std::array<double, K> s{};
    for (int c = 0; c < n; ++c)
      for (int q = 0; q < K; ++q) s[q] += part[static_cast<size_t>(c) * K + q];
    return s;
  }

  /// Index of the calling thread inside a loop of this team (0 outside), for scratch buffers.
  static int thread() { return omp_get_thread_num(); }

  /// body() on every thread of the team at once, in one OpenMP region (with one thread, or
  /// inside a region already, body() on the caller). Inside it each loop of this team (each,
  /// range, rangeSum, eachSum) runs every thread's share of the chunks, the same shares as
  /// outside, and ends in a barrier. So body() must be SPMD: every thread makes the same
  /// calls in the same order, its decisions only from values every thread sees the same
  /// (the sums of eachSum and rangeSum are returned to every thread, added in chunk order),
  /// and it writes shared data only in the loops or in single(). `maxSumSlots` bounds
  /// n * K over the region's sums. The shares stay as they were at the start; the threads'
  /// speeds over the region update them at its end.
  template <class Body>
  void region(size_t maxSumSlots, Body&& body) const {
    if (threads_ <= 1 || inRegion_ || omp_in_parallel()) {
      body();
      return;
    }
    for (auto& v : rpartial_)
      if (v.size() < maxSumSlots) v.assign(maxSumSlots, 0.0);
    if (!lanes_) lanes_ = std::make_unique<Lane[]>(kMaxThreads);
    for (int t = 0; t < threads_; ++t) lanes_[t].busy = lanes_[t].work = 0;
    int got = 0;
    inRegion_ = true;
#pragma omp parallel num_threads(threads_)
    {
#pragma omp single
      {
        // The barrier for the threads the runtime gave (a new one starts every sense at 0).
        got = omp_get_num_threads();
        if (!barrier_ || barrierThreads_ != got) {
          barrier_ = std::make_unique<SpinBarrier>(got, std::chrono::microseconds(200));
          barrierThreads_ = got;
          for (int t = 0; t < got; ++t) lanes_[t].sense = 0;
        }
        regionThreads_ = got;
      }  // implicit barrier
      Lane& me = lanes_[omp_get_thread_num()];
      me.parity = 0;
      me.serial = 0;
      body();
    }
    inRegion_ = false;
    if (got != threads_) return;  // the runtime gave fewer threads: the shares stay
    // The fraction of the shared loops each thread did, per second of them.
    double work[kMaxThreads], busy[kMaxThreads];
    for (int t = 0; t < got; ++t) {
      work[t] = lanes_[t].work;
      busy[t] = lanes_[t].busy;
    }
    fold(got, work, busy);
  }

  /// Inside a region: f() on thread 0 alone (its loops serial), then a barrier; outside, f().
  template <class F>
  void single(F&& f) const {
    if (!inRegion_) {
      f();
      return;
    }
    const int t = thread();
    Lane& me = lanes_[t];
    if (me.serial > 0) {
      f();
      return;
    }
    if (t == 0) {
      ++me.serial;
      f();
      --me.serial;
    }
    barrier_->wait(me.sense, t);
  }

 private:
  static int chunks(size_t n, size_t chunk) { return static_cast<int>((n + chunk - 1) / std::max<size_t>(1, chunk)); }
  // Shares of [0, n) in proportion to the threads' rates (each thread at least one chunk).
  void bounds(int n, int nt, int* bound) const {
    double total = 0;
    for (int t = 0; t < nt; ++t) total += rate_[static_cast<size_t>(t)];
    double acc = 0;
    bound[0] = 0;
    for (int t = 0; t < nt; ++t) {
      acc += rate_[static_cast<size_t>(t)];
      const int b = t + 1 == nt ? n : static_cast<int>(n * acc / total + 0.5);
      bound[t + 1] = std::clamp(b, bound[t] + 1, n - (nt - 1 - t));
    }
  }
  // Chunks per second of each thread in the last loop, relative to their mean, folded into
  // the rates with a short memory (the timing decides only who does which chunk, never the
  // arithmetic of a chunk).
  void learn(int nt, const int* bound, const double* busy) const {
    double work[kMaxThreads];
    for (int t = 0; t < nt; ++t) work[t] = bound[t + 1] - bound[t];
    fold(nt, work, busy);
  }
  // Work per second of each of the nt threads (work[t] done in busy[t] seconds), relative
  // to their mean, folded into the rates (a loop or a region too short to time is skipped).
  void fold(int nt, const double* work, const double* busy) const {
    double speed[kMaxThreads], mean = 0;
    for (int t = 0; t < nt; ++t) {
      if (!(busy[t] > 2e-6)) return;  // too short to time
      speed[t] = work[t] / busy[t];
      mean += speed[t] / nt;
    }
    for (int t = 0; t < nt; ++t) {
      double& r = rate_[static_cast<size_t>(t)];
      r = 0.9 * r + 0.1 * (speed[t] / mean);
    }
  }
  // A region's loop: this thread's share, then the barrier (inside single(), the whole
  // loop on thread 0 without one).
  template <class Body>
  void regionEach(int n, Body& body, bool serialOnly) const {
    const int t = thread();
    Lane& me = lanes_[t];
    if (me.serial > 0) {
      for (int c = 0; c < n; ++c) body(c);
      return;
    }
    if (n <= 0) return;  // no work on any thread: nothing to wait for
    const int nt = serialOnly ? 1 : std::min(regionThreads_, n);
    int bound[kMaxThreads + 1];
    bounds(n, nt, bound);
    if (t < nt) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int c = bound[t]; c < bound[t + 1]; ++c) body(c);
      if (nt == regionThreads_) {
        me.busy += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        me.work += static_cast<double>(bound[t + 1] - bound[t]) / n;
      }
    }
    barrier_->wait(me.sense, t);
  }
  // Per thread of a region, a cache line each.
  struct alignas(64) Lane {
    int sense = 0;       // the thread's barrier sense
    unsigned parity = 0;  // which sum buffer its next sum uses
    int serial = 0;      // > 0 inside single()
    double busy = 0, work = 0;  // seconds in shared loops, and the fraction of them done
  };
  int threads_ = 1;
  mutable std::vector<double> rate_ = std::vector<double>(1, 1.0);
  mutable std::vector<double> partial_;
  mutable bool inRegion_ = false;  // set and cleared by the caller, outside the OpenMP region
  mutable int regionThreads_ = 1;
  mutable int barrierThreads_ = 0;
  mutable std::unique_ptr<Lane[]> lanes_;
  mutable std::unique_ptr<SpinBarrier> barrier_;
  mutable std::vector<double> rpartial_[2];
};

}  // namespace cfddem::fluid
