#pragma once
// The deterministic thread schedule of the DEM step (DemSystem::run), apart from the physics:
//  - the particles are cut into chunks of kChunkParticles consecutive indices, whatever the
//    thread count; each thread has a home range of chunks, [home[t], home[t+1]), balanced by
//    work (particles and pairs);
//  - a pair whose partner lies in another chunk writes the partner's reaction to that pair's
//    slot, and the partner's chunk adds its slots afterwards in pair order, so every sum is
//    formed in one fixed order: the same bits for any thread count;
//  - a particle read by a pair of another home has a ghost, a packed copy of its position,
//    velocity and spin that its home thread writes after the kick, so that the particle
//    arrays stay in one core's cache (a cache line one core writes and the other reads costs
//    up to 0.4 us on these machines, docs/benchmarks.md); a ghost holds the same values as
//    its particle, so which one a pair reads changes no bit;
//  - run(): the lock-step loop of a run of steps. Per step, a kick phase over each thread's
//    home chunks; a serial part on thread 0 when any thread asks for it; a force phase in
//    which each thread takes its home chunks first, then those of its partner thread that are
//    still free, one at a time. Which thread computes a chunk changes no bit.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include <omp.h>

#include "cfddem/dem/NeighborList.hpp"
#include "cfddem/dem/ParticleStore.hpp"
#include "cfddem/common/SpinBarrier.hpp"
#include "cfddem/models/Vec3.hpp"

namespace cfddem::dem {

class ChunkSchedule {
 public:
  static constexpr uint32_t kChunkParticles = 64;
  static constexpr uint32_t kNoSlot = UINT32_MAX;

  /// A cross-chunk pair's reaction on its partner, on one cache line: the chunk that computes
  /// the pair writes one line and the partner's chunk reads one line (docs/benchmarks.md has
  /// the measurement against four separate arrays).
  struct alignas(64) Reaction {
    Vec3 force, torque;
    double roll = 0;
    uint32_t on = 0;     // the pair interacted this step
    float approach = 0;  // the contact's normal approach speed (the partner's first-contact record)
  };
  struct Kinematics {
    Vec3 x, v, w;
  };

  void setThreads(int threads) { nt_ = std::max(threads, 1); }
  int threads() const { return nt_; }

  static size_t chunkCount(size_t n) { return (n + kChunkParticles - 1) / kChunkParticles; }
  static size_t chunkBegin(size_t c) { return c * kChunkParticles; }
  static size_t chunkEnd(size_t c, size_t n) { return std::min(n, (c + 1) * kChunkParticles); }

  // ---- the index of the current neighbour list
  /// The home ranges, slots and ghosts for the pairs of `nl` over `parts`, ghosts exported.
  void index(const NeighborList& nl, const ParticleStore& parts);
  bool stale() const { return stale_; }
  void invalidate() { stale_ = true; }
  /// Home ranges for the current chunks and thread count: kept when the index holds for
  /// `parts`, else uniform shares and no ghosts (the force pass runs only after a build).
  void ensureHomes(const NeighborList& nl, const ParticleStore& parts);
  const std::vector<uint32_t>& homes() const { return home_; }
  /// Copies the particles of chunks [c0, c1) into their ghosts.
  void exportGhosts(const ParticleStore& parts, size_t c0, size_t c1);

  // ---- what the force loop reads and writes
  /// Slot of pair k of the neighbour list (kNoSlot: both in one chunk).
  uint32_t slot(uint32_t k) const { return crossSlot_[k]; }
  Reaction& reaction(uint32_t slot) { return cross_[slot]; }
  bool hasGhosts() const { return !pairGhost_.empty(); }
  /// The partner's ghost of pair k (kNoSlot: read the particle itself).
  uint32_t pairGhost(uint32_t k) const { return pairGhost_[k]; }
  const Kinematics& ghost(uint32_t g) const { return ghost_[g]; }
  /// Calls f(j, first, last) for each particle j of chunk c that receives slots, with its
  /// slots reaction(inSlot(q)) for q in [first, last), in pair order.
  template <class F>
  void forEachReceiver(size_t c, F&& f) const {
    for (uint32_t q0 = recvStart_[c]; q0 < recvStart_[c + 1]; ++q0) {
      const uint32_t j = receivers_[q0];
      f(j, inStart_[j], inStart_[j + 1]);
    }
  }
  const Reaction& inReaction(uint32_t q) const { return cross_[inSlot_[q]]; }

  // ---- the lock-step loop
  /// Runs `steps` steps. `work` provides, called from every thread:
  ///   std::pair<double, int> kick(size_t chunk, uint64_t s): the step's kick and drift of the
  ///       chunk; its largest squared displacement and whether a particle needs the serial
  ///       part (outside the plain region);
  ///   bool serialDue(uint64_t s): the serial part is due anyway (read before the barrier);
  ///   bool moved(double maxDisp2): the largest displacement asks for it;
  ///   bool everyStep(): the serial part runs every step (its first job is then per step);
  ///   void serial(uint64_t s, bool due): the serial part, on thread 0 (may re-index);
  ///   void force(size_t chunk): the chunk's forces;
  ///   void finish(size_t chunk): after the last step (the closing half-kick).
  template <class Work>
  void run(uint64_t steps, const ParticleStore& parts, Work& work);

 private:
  /// Prefetches the lines of other homes that thread tid's kick (or force) phase will read or write.
  void prefetch(int tid, bool kickPhase) const;

  /// The chunks [lo, hi) not yet taken in one segment of a phase, packed in one word so that
  /// two threads can take from its two ends; on its own cache line.
  struct alignas(64) Segment {
    std::atomic<uint64_t> range{0};
    void reset(size_t lo, size_t hi) { range.store((static_cast<uint64_t>(hi) << 32) | lo, std::memory_order_relaxed); }
  };
  /// The force phase's chunks, in one segment per pair of threads (a lone last thread has its
  /// own): the home ranges of threads 2p and 2p + 1. The even thread takes chunks upward from
  /// the segment's start and the odd one downward from its end until they meet, each first
  /// taking its whole home range at once.
  class Phase {
   public:
    Phase(int threads, const std::vector<uint32_t>& home)
        : nt_(threads), home_(home), seg_(static_cast<size_t>((threads + 1) / 2)) {}
    /// By the segment's even thread, while no thread takes from this phase.
    void reset(int tid) {
      if (tid % 2 != 0) return;
      const auto [lo, hi] = bounds(tid);
      seg_[static_cast<size_t>(tid / 2)].reset(lo, hi);
    }
    void resetAll() {
      for (int t = 0; t < nt_; t += 2) reset(t);
    }
    /// The chunks of tid's segment, its own end first.
    template <class Work>
    void take(int tid, Work&& work) {
      std::atomic<uint64_t>& r = seg_[static_cast<size_t>(tid / 2)].range;
      const bool up = tid % 2 == 0;
      const size_t homeEnd = home_[static_cast<size_t>(tid) + (up ? 1 : 0)];  // the home bound inside the segment
      uint64_t cur = r.load(std::memory_order_relaxed);
      bool first = true;
      for (;;) {
        const uint64_t lo = cur & 0xffffffffu, hi = cur >> 32;
        if (lo >= hi) return;
        uint64_t n = 1;
        if (first) n = std::max<uint64_t>(1, up ? (homeEnd > lo ? homeEnd - lo : 0) : (hi > homeEnd ? hi - homeEnd : 0));
        n = std::min<uint64_t>(n, hi - lo);
        const uint64_t next = up ? (hi << 32) | (lo + n) : ((hi - n) << 32) | lo;
        if (!r.compare_exchange_weak(cur, next, std::memory_order_relaxed)) continue;
        first = false;
        if (up) {
          for (uint64_t c = lo; c < lo + n; ++c) work(static_cast<size_t>(c));
        } else {
          for (uint64_t c = hi; c-- > hi - n;) work(static_cast<size_t>(c));
        }
        cur = r.load(std::memory_order_relaxed);
      }
    }

   private:
    std::pair<size_t, size_t> bounds(int tid) const {
      const size_t first = static_cast<size_t>(tid / 2 * 2), nt = static_cast<size_t>(nt_);
      return {home_[first], home_[std::min(first + 2, nt)]};
    }
    int nt_;
    const std::vector<uint32_t>& home_;
    std::vector<Segment> seg_;
  };
  /// Per-thread results of a kick phase, padded to its own cache line.
  struct alignas(64) ThreadSlot {
    double maxDisp2 = 0;
    int outside = 0;
  };

  int nt_ = 1;
  bool stale_ = true;
  std::vector<uint32_t> home_;                   // nt + 1 chunk bounds
  std::vector<uint32_t> crossSlot_;              // per particle-particle pair: its slot or kNoSlot
  std::vector<uint32_t> inStart_, inSlot_;       // CSR: the slots acting on particle j, ascending
  std::vector<uint32_t> recvStart_, receivers_;  // CSR per chunk: its particles with slots
  std::vector<Reaction> cross_;                  // per slot
  std::vector<uint32_t> crossHomeStart_;         // nt + 1: the slots whose partner lies in home t, from another home
  std::vector<uint32_t> pairGhost_;              // per particle-particle pair: the partner's ghost or kNoSlot
  std::vector<uint32_t> ghostOf_;                // per ghost: its particle (ascending)
  std::vector<uint32_t> ghostStart_;             // CSR per chunk: its particles' ghosts
  std::vector<Kinematics> ghost_;
};

// ---------------------------------------------------------------- implementation

template <class Work>
void ChunkSchedule::run(uint64_t steps, const ParticleStore& parts, Work& work) {
  const int nt = nt_;
  std::vector<ThreadSlot> slots(static_cast<size_t>(nt));
  SpinBarrier barrier(nt);
  // The chunks of the force phase (home ranges first, then whatever a free thread can take);
  // its segments are reset during the kick phase (between two barriers that no thread
  // crosses while it takes from them) and again after the serial part (which may change the
  // particle count and the homes). Each thread kicks its home range.
  Phase forcePhase(nt, home_);
  const bool everyStep = work.everyStep();
#pragma omp parallel num_threads(nt)
  {
    const int tid = omp_get_thread_num();
    int sense = 0;
    for (uint64_t s = 0; s < steps; ++s) {
      forcePhase.reset(tid);
      // Kick and drift chunk by chunk and write the ghosts; note whether the serial part must run.
      double md = 0;
      int outside = 0;
      const size_t h0 = home_[static_cast<size_t>(tid)], h1 = home_[static_cast<size_t>(tid) + 1];
      if (s > 0) prefetch(tid, true);
      for (size_t c = h0; c < h1; ++c) {
        const auto [m, o] = work.kick(c, s);
        exportGhosts(parts, c, c + 1);
        md = std::max(md, m);
        outside |= o;
      }
      slots[static_cast<size_t>(tid)].maxDisp2 = md;
      slots[static_cast<size_t>(tid)].outside = outside;
      // Read before the barrier: after it, thread 0 may already be in the serial part. A
      // thread that read it after that would take another decision, skip the serial part's
      // barrier and compute forces during the rebuild (the ThreadSanitizer test tsan_dem_threads).
      bool serial = work.serialDue(s);
      barrier.wait(sense, tid);
      double mdAll = 0;
      for (const auto& sl : slots) {
        if (sl.outside) serial = true;
        mdAll = std::max(mdAll, sl.maxDisp2);
      }
      if (work.moved(mdAll)) serial = true;
      if (serial || everyStep) {
        // Every thread reached the same decision from the same slots.
        if (tid == 0) {
          work.serial(s, serial);
          if (serial) forcePhase.resetAll();
          // The serial part may have changed particles after their kick: the ghosts again.
          exportGhosts(parts, 0, chunkCount(parts.size()));
        }
        barrier.wait(sense, tid);
      }
      prefetch(tid, false);
      forcePhase.take(tid, [&](size_t c) { work.force(c); });
      barrier.wait(sense, tid);
    }
    for (size_t c = home_[static_cast<size_t>(tid)]; c < home_[static_cast<size_t>(tid) + 1]; ++c) work.finish(c);
  }
}

}  // namespace cfddem::dem
