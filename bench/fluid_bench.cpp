// fluid_bench: time per fluid step at dt_fluid on the study's box with the default grain
// (issue 4, item 7). Usage: fluid_bench [--nx N --ny N --nz N] [--warmup N] [--steps N]
// [--config FILE] [--threads N]. Prints the phase split, a state fingerprint, `cpu_ms_per_step <value>`
// (process CPU time) and, as its last two lines, `ms_per_step <value>` (wall) and
// `linear_iterations_per_step <pressure> <momentum>`. One thread unless --threads (the
// fingerprint is the same for every thread count).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <string>

#include "FluidService.hpp"
#include "RunConfig.hpp"

using namespace cfddem;

namespace {
int run(int argc, char** argv) {
  std::string config = std::string(CFDDEM_BENCH_SOURCE_DIR) + "/fluid_bench.yaml";
  int n[3] = {29, 29, 86}, warmup = 20, steps = 100, threads = 1;
  for (int i = 1; i < argc; ++i) {
    auto next = [&](const char* name) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fluid_bench: %s needs a value\n", name);
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    auto count = [&](const char* name, int lo) {
      const std::string v = next(name);
      size_t used = 0;
      int x = 0;
      try {
        x = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || x < lo) {
        std::fprintf(stderr, "fluid_bench: %s expects an integer >= %d, got '%s'\n", name, lo, v.c_str());
        std::exit(2);
      }
      return x;
    };
    if (!std::strcmp(argv[i], "--nx")) n[0] = count("--nx", 1);
    else if (!std::strcmp(argv[i], "--ny")) n[1] = count("--ny", 1);
    else if (!std::strcmp(argv[i], "--nz")) n[2] = count("--nz", 1);
    else if (!std::strcmp(argv[i], "--warmup")) warmup = count("--warmup", 0);
    else if (!std::strcmp(argv[i], "--steps")) steps = count("--steps", 1);
    else if (!std::strcmp(argv[i], "--config")) config = next("--config");
    else if (!std::strcmp(argv[i], "--threads")) threads = count("--threads", 1);
    else {
      std::fprintf(stderr, "fluid_bench: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  orch::RunConfig rc;
  try {
    rc = orch::loadRunConfig(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  cfddem::protocol::pb::Configure c = rc.fluidConfigure;
  c.mutable_fluid()->mutable_grid_x()->set_cells(n[0]);
  c.mutable_fluid()->mutable_grid_y()->set_cells(n[1]);
  c.mutable_fluid()->mutable_grid_z()->set_cells(n[2]);
  c.mutable_fluid()->set_threads(static_cast<uint32_t>(threads));
  fluid::Grid grid;
  std::vector<fluid::Sphere> grains;
  fluid::FluidParams prm;
  try {
    fluid::buildFromSetup(c, grid, grains, prm);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "fluid_bench: %s: %s\n", config.c_str(), e.what());
    return 2;
  }
  fluid::FluidSolver s;
  s.setup(grid, grains, prm);
  size_t solid = 0;
  for (auto q : s.solidCells()) solid += q;
  std::printf("grid %d x %d x %d = %zu cells, %zu fluid, dt %g s, %d warm-up + %d timed steps\n", n[0], n[1], n[2],
              grid.cells(), grid.cells() - solid, c.dt_fluid(), warmup, steps);
  for (int i = 0; i < warmup; ++i) s.step(c.dt_fluid());
  fluid::StepStats sum;
  long pit = 0, mit = 0;
  // Process CPU time beside the wall time: OpenFOAM's ExecutionTime, which the reference
  // bench quotes, is CPU time, so on a shared core the two are compared CPU to CPU.
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    const auto st = s.step(c.dt_fluid());
    pit += st.pressureIterations;
    mit += st.momentumIterations;
    sum.tAssemble += st.tAssemble;
    sum.tMomentum += st.tMomentum;
    sum.tPressureBuild += st.tPressureBuild;
    sum.tPressureSolve += st.tPressureSolve;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double ms = 1e3 * wall / steps;
  std::printf("phases ms/step: momentum assembly %.3f, momentum solve %.3f, pressure assembly %.3f, pressure solve "
              "%.3f, other %.3f\n",
              1e3 * sum.tAssemble / steps, 1e3 * sum.tMomentum / steps, 1e3 * sum.tPressureBuild / steps,
              1e3 * sum.tPressureSolve / steps,
              ms - 1e3 * (sum.tAssemble + sum.tMomentum + sum.tPressureBuild + sum.tPressureSolve) / steps);
  std::printf("pressure_drop %.10g Pa\n", s.pressureDrop());
  // A fingerprint of the final state (sum of the pressure and of each velocity component),
  // to see whether a change of the solver left the results bit-identical.
  double fp[4] = {0, 0, 0, 0};
  for (double v : s.pressure()) fp[0] += v;
  for (int d = 0; d < 3; ++d)
    for (double v : s.velocity(d)) fp[1 + d] += v;
  std::printf("state_fingerprint %.17g %.17g %.17g %.17g\n", fp[0], fp[1], fp[2], fp[3]);
  std::printf("cpu_ms_per_step %.4f\n", 1e3 * cpu / steps);
  std::printf("ms_per_step %.4f\n", ms);
  std::printf("linear_iterations_per_step %.2f %.2f\n", static_cast<double>(pit) / steps,
              static_cast<double>(mit) / steps);
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
