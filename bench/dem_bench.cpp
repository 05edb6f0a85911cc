// dem_bench: DEM throughput on the packed bed of the reference LIGGGHTS deck (issue 3,
// item 8). Phase A: deposition from random positions (timed, reported); phase B: the
// packed bed (timed). Last lines: particle_steps_per_s and contacts_per_particle.
//
// usage: dem_bench [--threads N] [--settle STEPS] [--steps STEPS] [--particles N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "cfddem/dem/DemSystem.hpp"
#include "RunConfig.hpp"

using namespace cfddem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int threads = 1;
  uint64_t settle = 200000, steps = 100000;
  int particles = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--threads") threads = std::atoi(argv[i + 1]);
    else if (a == "--settle") settle = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--steps") steps = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--particles") particles = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: dem_bench [--threads N] [--settle STEPS] [--steps STEPS] [--particles N]\n");
      return 2;
    }
  }
  orch::RunConfig rc = orch::loadRunConfig(std::string(CFDDEM_BENCH_SOURCE_DIR) + "/dem_bench.yaml");
  v1::Configure c = rc.demConfigure;
  c.mutable_dem()->set_threads(static_cast<uint32_t>(threads));
  for (int f = 4; f < 6; ++f) c.mutable_dem()->mutable_domain()->set_particle_boundary(f, v1::BOUNDARY_KIND_SYMMETRY);
  // On the heap, as in dem_service (the object must not share cache lines with a stack).
  auto system = std::make_unique<dem::DemSystem>(c);
  dem::DemSystem& s = *system;
  // Random non-overlapping centres, z in [4, 58] um, at least 1.3 um apart (as init.data).
  dem::Rng rng(rc.seed);
  const double dmin2 = 1.3e-6 * 1.3e-6;
  dem::Box box;
  box.lo = {0, 0, 0};
  box.hi = {20e-6, 20e-6, 60e-6};
  box.periodic[0] = box.periodic[1] = true;
  std::vector<dem::Vec3> placed;
  while (static_cast<int>(placed.size()) < particles) {
    const dem::Vec3 p{rng.uniform(0, 20e-6), rng.uniform(0, 20e-6), rng.uniform(4e-6, 58e-6)};
    bool ok = true;
    for (const auto& q : placed)
      if (dem::norm2(box.minimumImage(p - q)) < dmin2) {
        ok = false;
        break;
      }
    if (ok) placed.push_back(p);
  }
  for (const auto& p : placed) s.addParticle(p, {});
  std::printf("dem_bench: %d particles, %d thread(s), law %s\n", particles, threads, s.law().describe().c_str());
  auto t0 = Clock::now();
  s.run(settle);
  const double ta = std::chrono::duration<double>(Clock::now() - t0).count();
  auto d = s.diagnostics();
  std::printf("phase A (deposition): %llu steps in %.2f s = %.3g particle-steps/s; contacts pp %llu, wall %llu, "
              "max overlap/d %.3f, kinetic energy %.3g J\n",
              static_cast<unsigned long long>(settle), ta, particles * static_cast<double>(settle) / ta,
              static_cast<unsigned long long>(d.contactsPP), static_cast<unsigned long long>(d.contactsPW),
              d.maxOverlapRatio, d.kineticEnergy);
  const uint64_t buildsA = d.neighborBuilds;
  // Phase B in windows of 100 sub-steps, as dem_service runs it; each window timed, so that
  // the median window shows the speed without the machine's stalls (a shared 2-core VM).
  const uint64_t window = 100;
  std::vector<double> windowSeconds;
  t0 = Clock::now();
  for (uint64_t done = 0; done < steps; done += window) {
    const auto w0 = Clock::now();
    s.run(std::min(window, steps - done));
    windowSeconds.push_back(std::chrono::duration<double>(Clock::now() - w0).count());
  }
  const double tb = std::chrono::duration<double>(Clock::now() - t0).count();
  d = s.diagnostics();
  const double cpp = (2.0 * d.contactsPP + d.contactsPW) / particles;
  std::printf("phase B (packed bed): %llu steps in %.2f s; contacts pp %llu, wall %llu, neighbour builds %llu, "
              "max overlap/d %.3f\n",
              static_cast<unsigned long long>(steps), tb, static_cast<unsigned long long>(d.contactsPP),
              static_cast<unsigned long long>(d.contactsPW), static_cast<unsigned long long>(d.neighborBuilds - buildsA),
              d.maxOverlapRatio);
  std::printf("particle_steps_per_s %.4g\n", particles * static_cast<double>(steps) / tb);
  std::sort(windowSeconds.begin(), windowSeconds.end());
  const double median = windowSeconds[windowSeconds.size() / 2], best = windowSeconds.front();
  std::printf("window_median_particle_steps_per_s %.4g (best window %.4g; %zu windows of %llu steps)\n",
              particles * static_cast<double>(window) / median, particles * static_cast<double>(window) / best,
              windowSeconds.size(), static_cast<unsigned long long>(window));
  // The per-window analysis the DEM service runs after each window's 100 sub-steps (deposit
  // flags, capture counting, diagnostics), against the sub-steps' time (issue 11, item 5).
  {
    const int reps = 200;
    const auto ta0 = Clock::now();
    uint64_t sink = 0;
    for (int r = 0; r < reps; ++r) {
      const auto contacts = s.contactSummary();
      s.countCaptures(contacts.deposited);
      sink += s.diagnostics(contacts).deposited;
    }
    const double tAnalysis = std::chrono::duration<double>(Clock::now() - ta0).count() / reps;
    const double tWindow = tb / static_cast<double>(steps) * 100.0;
    std::printf("window_analysis_us %.1f (%.2f %% of a 100-sub-step window, %.1f us; %llu deposited)\n", 1e6 * tAnalysis,
                100.0 * tAnalysis / tWindow, 1e6 * tWindow, static_cast<unsigned long long>(sink / reps));
  }
  std::printf("contacts_per_particle %.3f\n", cpp);
  return 0;
}
