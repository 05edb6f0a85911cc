// tsan_fluid_threads (issue 11, item 2): the fluid's threaded step (Team.hpp) on 2 threads
// under ThreadSanitizer (built with clang -fsanitize=thread in a sub-build, OpenMP through
// LLVM's libomp with its Archer tool so that TSan sees the runtime's synchronisation): the
// study's box and grid with a moving particle cloud, so every threaded loop runs (momentum
// assembly and sweeps, the pressure hierarchy's rebuild, the slab-coloured smoother, the
// Krylov sums, the corrector). TSan reports a data race and exits 66.
//
// usage: tsan_fluid_threads STUDY.yaml [STEPS]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include "FluidCase.hpp"
#include "cfddem/fluid/FluidService.hpp"
#include "ParticleCloud.hpp"
#include "RunConfig.hpp"

using namespace cfddem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tsan_fluid_threads STUDY.yaml [STEPS]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 4;
  const protocol::pb::Configure c = test::fluidConfigure(argv[1], 2);
  fluid::FluidSolver s;
  test::setUpFluid(s, c);
  test::ParticleCloud cloud(200, 3);
  int pressureIterations = 0;
  for (int step = 0; step < steps; ++step) {
    s.setParticles(cloud.size(), cloud.ids.data(), cloud.x.data(), cloud.v.data(), cloud.r.data(), cloud.drag.data(),
                   c.dt_fluid());
    pressureIterations += s.step(c.dt_fluid()).pressureIterations;
    cloud.move(20.0 * c.dt_fluid());
  }
  std::printf("tsan_fluid_threads: %d steps of %zu cells on 2 threads, %d pressure iterations, pressure drop %g Pa\n",
              steps, s.grid().cells(), pressureIterations, s.pressureDrop());
  if (pressureIterations == 0 || !std::isfinite(s.pressureDrop())) {
    std::fprintf(stderr, "tsan_fluid_threads: the case did not exercise the threaded solver\n");
    return 1;
  }
  return 0;
}
