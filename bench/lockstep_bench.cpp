// lockstep_bench: what this machine gives two threads that wait for each other (issue 11,
// item 4). Each thread works on its own buffer (no shared data at all) in steps shaped like
// the threaded DEM's: a short piece (the kick, 1/8 of the step), the DEM's spin barrier, a
// long piece (the forces, 7/8), the barrier again. Three modes, interleaved round by round
// so that they see the same machine: one thread alone (core 0), two threads without the
// barriers (free), two threads with them (lock-step). The DEM cannot scale better than the
// lock-step figure: whatever it loses beyond it is the DEM's own.
// It also times a cache line passed between the two cores (a ping-pong on one atomic): the
// price of every line the DEM's threads share (the barriers, the particles at the threads'
// boundary), which this machine's placement of its two virtual cores can change from hour to
// hour.
//
// usage: lockstep_bench [--step-us MICROSECONDS] [--rounds N] [--seconds PER_MODE]
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "cfddem/common/SpinBarrier.hpp"

namespace {

using Clock = std::chrono::steady_clock;

void pinTo(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

/// Private work: `n` square-root updates walking a 256 kB buffer from `cursor` (each core's
/// share of the DEM's 1000-particle bed is about that size), one element per cache line.
double work(std::vector<double>& buf, size_t& cursor, int n) {
  double acc = 0;
  for (int k = 0; k < n; ++k) {
    buf[cursor] = std::sqrt(buf[cursor] * 1.0001 + 0.5);
    acc += buf[cursor];
    cursor += 8;
    if (cursor >= buf.size()) cursor = 0;
  }
  return acc;
}

enum class Mode { Alone, Free, LockStep };

/// Seconds per step in `mode`, averaged over the threads that ran.
double runMode(Mode mode, int shortWork, int longWork, int steps) {
  const int nt = mode == Mode::Alone ? 1 : 2;
  cfddem::SpinBarrier barrier(nt);
  std::vector<double> seconds(static_cast<size_t>(nt), 0.0);
  auto body = [&](int t) {
    pinTo(t);
    std::vector<double> buf(32768, 1.0);
    size_t cursor = 0;
    volatile double sink = 0;
    int sense = 0;
    const auto t0 = Clock::now();
    for (int s = 0; s < steps; ++s) {
      sink = sink + work(buf, cursor, shortWork);
      if (mode == Mode::LockStep) barrier.wait(sense, t);
      sink = sink + work(buf, cursor, longWork);
      if (mode == Mode::LockStep) barrier.wait(sense, t);
    }
    seconds[static_cast<size_t>(t)] = std::chrono::duration<double>(Clock::now() - t0).count() / steps;
  };
  std::vector<std::thread> team;
  for (int t = 0; t < nt; ++t) team.emplace_back(body, t);
  for (auto& th : team) th.join();
  double sum = 0;
  for (double v : seconds) sum += v;
  return sum / nt;
}

/// Nanoseconds for one line to go from one core to the other and back (a round trip of a
/// ping-pong on one atomic between threads pinned to cores 0 and 1).
double roundTripNs(int trips) {
  alignas(64) std::atomic<int> ball{0};
  std::thread other([&] {
    pinTo(1);
    for (int k = 0; k < trips; ++k) {
      while (ball.load(std::memory_order_acquire) != 2 * k + 1) _mm_pause();
      ball.store(2 * k + 2, std::memory_order_release);
    }
  });
  double ns = 0;
  std::thread self([&] {
    pinTo(0);
    const auto t0 = Clock::now();
    for (int k = 0; k < trips; ++k) {
      ball.store(2 * k + 1, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != 2 * k + 2) _mm_pause();
    }
    ns = 1e9 * std::chrono::duration<double>(Clock::now() - t0).count() / trips;
  });
  self.join();
  other.join();
  return ns;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  double stepUs = 60;  // the threaded DEM's step at 1000 particles, per thread
  int rounds = 10;
  double perMode = 0.5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--step-us") stepUs = std::atof(argv[i + 1]);
    else if (a == "--rounds") rounds = std::atoi(argv[i + 1]);
    else if (a == "--seconds") perMode = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: lockstep_bench [--step-us MICROSECONDS] [--rounds N] [--seconds PER_MODE]\n");
      return 2;
    }
  }
  if (!(stepUs > 0) || rounds < 1 || !(perMode > 0)) {
    std::fprintf(stderr, "lockstep_bench: --step-us and --seconds must be > 0, --rounds >= 1\n");
    return 2;
  }
  if (std::thread::hardware_concurrency() < 2) {
    std::fprintf(stderr, "lockstep_bench: needs 2 cores\n");
    return 2;
  }
  // Calibrate one pass alone on core 0, then size the two pieces.
  double updateSeconds = 0;
  {
    std::thread cal([&] {
      pinTo(0);
      std::vector<double> buf(32768, 1.0);
      size_t cursor = 0;
      volatile double sink = work(buf, cursor, 100000);
      const auto t0 = Clock::now();
      sink = sink + work(buf, cursor, 2000000);
      updateSeconds = std::chrono::duration<double>(Clock::now() - t0).count() / 2000000;
    });
    cal.join();
  }
  const int total = std::max(8, static_cast<int>(std::lround(stepUs * 1e-6 / updateSeconds)));
  const int shortWork = std::max(1, total / 8), longWork = total - shortWork;
  const int steps = std::max(10, static_cast<int>(perMode / (stepUs * 1e-6)));
  std::printf("lockstep_bench: step of %d + %d updates (%.1f us alone), %d steps per mode, %d rounds\n", shortWork,
              longWork, 1e6 * (shortWork + longWork) * updateSeconds, steps, rounds);
  std::vector<double> freeUp, lockUp, lockOverFree, trip;
  for (int r = 0; r < rounds; ++r) {
    const double alone = runMode(Mode::Alone, shortWork, longWork, steps);
    const double free = runMode(Mode::Free, shortWork, longWork, steps);
    const double lock = runMode(Mode::LockStep, shortWork, longWork, steps);
    // Two threads' throughput against one thread's: 2 t_alone / t_mode.
    freeUp.push_back(2 * alone / free);
    lockUp.push_back(2 * alone / lock);
    lockOverFree.push_back(free / lock);
    trip.push_back(roundTripNs(200000));
    std::printf("round %d: alone %.1f us/step, free %.1f, lock-step %.1f: two threads free %.2fx, lock-step %.2fx; a line's round trip between "
                "the cores %.0f ns\n",
                r, 1e6 * alone, 1e6 * free, 1e6 * lock, freeUp.back(), lockUp.back(), trip.back());
  }
  auto lo = [](std::vector<double> v) { return *std::min_element(v.begin(), v.end()); };
  auto hi = [](std::vector<double> v) { return *std::max_element(v.begin(), v.end()); };
  std::printf("free_speedup median %.3f (%.2f-%.2f)\n", median(freeUp), lo(freeUp), hi(freeUp));
  std::printf("lockstep_speedup median %.3f (%.2f-%.2f)\n", median(lockUp), lo(lockUp), hi(lockUp));
  std::printf("lockstep_over_free median %.3f (%.2f-%.2f)\n", median(lockOverFree), lo(lockOverFree),
              hi(lockOverFree));
  std::printf("core_round_trip_ns median %.0f (%.0f-%.0f)\n", median(trip), lo(trip), hi(trip));
  return 0;
}
