// tsan_dem_threads (issue 11, item 4): the DEM's threaded step loop with 2 threads under
// ThreadSanitizer (built with clang -fsanitize=thread in a sub-build, OpenMP through LLVM's
// libomp with its Archer tool so that TSan sees the runtime's synchronisation). The case
// (threads.yaml) makes every serial event frequent. TSan reports a data race and exits 66;
// otherwise this prints what it exercised and checks that each event happened.
//
// ROLLING overrides the case's rolling law: with cdt (the study's) the serial part runs only
// at insertions and rebuilds, so the force phase reads the ghosts that the other thread
// wrote after its kick (DemSystem.hpp).
//
// usage: tsan_dem_threads CASE.yaml [STEPS] [ROLLING]
#include <cstdio>
#include <exception>
#include <cstdlib>
#include <memory>
#include <string>

#include "cfddem/dem/DemSystem.hpp"
#include "RunConfig.hpp"

using namespace cfddem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tsan_dem_threads CASE.yaml [STEPS] [ROLLING]\n");
    return 2;
  }
  const uint64_t steps = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 4000;
  orch::RunConfig rc = orch::loadRunConfig(argv[1]);
  if (argc > 3) rc.demConfigure.mutable_dem()->mutable_contact()->set_rolling(argv[3]);
  std::unique_ptr<dem::DemSystem> system;
  try {
    system = std::make_unique<dem::DemSystem>(rc.demConfigure);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsan_dem_threads: %s: %s\n", argv[1], e.what());
    return 2;
  }
  dem::DemSystem& s = *system;
  // A uniform fluid along z carries the particles through the outlet (Stokes drag 3 pi mu d).
  s.setUniformFluid(3.0 * 3.14159265358979 * 1.467e-3 * 1e-6, {0.0, 0.0, 40.0}, {0.0, 0.0, 0.0});
  const uint64_t window = rc.demConfigure.substeps();
  uint64_t done = 0;
  while (done < steps) {
    s.resetDragAccumulators();
    s.run(window);
    done += window;
  }
  const auto d = s.diagnostics();
  std::printf("tsan_dem_threads: %llu steps on %u threads: generated %llu, penetrated %llu, in domain %llu, neighbour "
              "builds %llu, contacts pp %llu pg %llu\n",
              static_cast<unsigned long long>(done), rc.demConfigure.dem().threads(),
              static_cast<unsigned long long>(d.generated), static_cast<unsigned long long>(d.penetrated),
              static_cast<unsigned long long>(d.inDomain), static_cast<unsigned long long>(d.neighborBuilds),
              static_cast<unsigned long long>(d.contactsPP), static_cast<unsigned long long>(d.contactsPG));
  if (rc.demConfigure.dem().threads() < 2 || d.generated == 0 || d.penetrated == 0 || d.neighborBuilds < 10 ||
      d.contactsPP + d.contactsPG == 0) {
    std::fprintf(stderr, "tsan_dem_threads: the case did not exercise the threaded loop's serial events\n");
    return 1;
  }
  return 0;
}
