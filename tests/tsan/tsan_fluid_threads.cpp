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
#include <random>

#include "FluidService.hpp"
#include "RunConfig.hpp"

using namespace cfddem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tsan_fluid_threads STUDY.yaml [STEPS]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 4;
  orch::RunConfig rc = orch::loadRunConfig(argv[1]);
  protocol::pb::Configure c = rc.fluidConfigure;
  c.mutable_fluid()->set_threads(2);
  fluid::Grid grid;
  std::vector<fluid::Sphere> grains;
  fluid::FluidParams prm;
  fluid::buildFromSetup(c, grid, grains, prm);
  fluid::FluidSolver s;
  s.setup(grid, grains, prm);
  const size_t n = 200;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(1e-6, 19e-6), uz(2e-6, 26e-6), uv(-0.05, 0.05);
  std::vector<uint64_t> ids(n);
  std::vector<double> x(3 * n), v(3 * n), r(n, 0.5e-6), f(3 * n);
  for (size_t q = 0; q < n; ++q) {
    ids[q] = q + 1;
    x[3 * q] = ux(rng);
    x[3 * q + 1] = ux(rng);
    x[3 * q + 2] = uz(rng);
    for (int d = 0; d < 3; ++d) v[3 * q + d] = (d == 2 ? 0.5 : 0.0) + uv(rng);
    for (int d = 0; d < 3; ++d) f[3 * q + d] = 1e-9 * uv(rng);
  }
  int pressureIterations = 0;
  for (int step = 0; step < steps; ++step) {
    s.setParticles(n, ids.data(), x.data(), v.data(), r.data(), f.data(), c.dt_fluid());
    pressureIterations += s.step(c.dt_fluid()).pressureIterations;
    for (size_t q = 0; q < 3 * n; ++q) x[q] += 20.0 * c.dt_fluid() * v[q];
  }
  std::printf("tsan_fluid_threads: %d steps of %zu cells on 2 threads, %d pressure iterations, pressure drop %g Pa\n",
              steps, grid.cells(), pressureIterations, s.pressureDrop());
  if (pressureIterations == 0 || !std::isfinite(s.pressureDrop())) {
    std::fprintf(stderr, "tsan_fluid_threads: the case did not exercise the threaded solver\n");
    return 1;
  }
  return 0;
}
