#pragma once
// A fluid solver set up from a run config's fluid section as the fluid service does (the
// orchestrator's config factory, then buildFromSetup), on a given thread count
// (test_fluid_threads, test_fluid_pressure_guess, test_fluid_viscous_paths,
// tsan_fluid_threads). Header-only: the ThreadSanitizer sub-build links no test support
// library.
#include <cstdint>
#include <string>
#include <vector>

#include "cfddem/fluid/FluidService.hpp"
#include "RunConfig.hpp"

namespace cfddem::test {

/// The fluid's Configure message of the config at `path`, with `threads` fluid threads.
inline protocol::pb::Configure fluidConfigure(const std::string& path, int threads) {
  orch::RunConfig rc = orch::loadRunConfig(path);
  protocol::pb::Configure c = rc.fluidConfigure;
  c.mutable_fluid()->set_threads(static_cast<uint32_t>(threads));
  return c;
}

/// Sets `s` up from `c` (grid, grains, parameters) as FluidService::configure does.
inline void setUpFluid(fluid::FluidSolver& s, const protocol::pb::Configure& c) {
  fluid::Grid grid;
  std::vector<fluid::Sphere> grains;
  fluid::FluidParams prm;
  fluid::buildFromSetup(c, grid, grains, prm);
  s.setup(grid, grains, prm);
}

}  // namespace cfddem::test
