// fluid_bench: time per fluid step at dt_fluid on the study's box with the default grain
// (issue 4, item 7). Usage: fluid_bench [--nx N --ny N --nz N] [--warmup N] [--steps N]
// [--config FILE] [--threads N] [--particles N]. Prints the phase split, a state fingerprint, `cpu_ms_per_step <value>`
// (process CPU time) and, as its last two lines, `ms_per_step <value>` (wall) and
// `linear_iterations_per_step <pressure> <momentum>`. One thread unless --threads (the
// fingerprint is the same for every thread count). With --particles N every step is a coupled
// window as fluid_service runs it (setParticles, step, sample with div tau when the case's
// particle_forces asks for it) for N seeded particles drifting with the inlet velocity,
// and `coupling ms/step` gives setParticles + sample.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "cfddem/fluid/FluidService.hpp"
#include "RunConfig.hpp"

using namespace cfddem;

namespace {
int run(int argc, char** argv) {
  std::string config = std::string(CFDDEM_BENCH_SOURCE_DIR) + "/fluid_bench.yaml";
  int n[3] = {29, 29, 86}, warmup = 20, steps = 100, threads = 1, particles = 0;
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
    else if (!std::strcmp(argv[i], "--particles")) particles = count("--particles", 0);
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
  // Seeded particles (1 um) in the fluid of the box between the inlet and the grain's top,
  // moving with the inlet velocity plus a little scatter; a drag of the study's order.
  const double dt = c.dt_fluid();
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = grid.ax[a].node.front();
    hi[a] = grid.ax[a].node.back();
  }
  std::vector<uint64_t> pid;
  std::vector<double> px, pv, pr, pf;
  {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double rad = 0.5e-6;
    while (pid.size() < static_cast<size_t>(particles)) {
      double x[3];
      for (int a = 0; a < 3; ++a) x[a] = lo[a] + rad + (hi[a] - lo[a] - 2 * rad) * unit(rng) * (a == 2 ? 0.8 : 1.0);
      bool inGrain = false;
      for (const auto& g : grains) {
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += (x[a] - g.c[a]) * (x[a] - g.c[a]);
        inGrain = inGrain || d2 < (g.r + rad) * (g.r + rad);
      }
      if (inGrain) continue;
      pid.push_back(pid.size() + 1);
      for (int a = 0; a < 3; ++a) {
        px.push_back(x[a]);
        pv.push_back((a == 2 ? prm.inletVelocity : 0.0) + 0.01 * (unit(rng) - 0.5));
        pf.push_back((a == 2 ? 7e-9 : 0.0) + 1e-10 * (unit(rng) - 0.5));
      }
      pr.push_back(rad);
    }
  }
  const bool tau = prm.viscousParticleForce;
  double tCoupling = 0;
  std::vector<double> su, sg, se, sb, ss;
  auto window = [&](bool timed) {
    if (particles == 0) return s.step(dt);
    const auto a = std::chrono::steady_clock::now();
    s.setParticles(pid.size(), pid.data(), px.data(), pv.data(), pr.data(), pf.data(), dt);
    const auto b = std::chrono::steady_clock::now();
    const auto st = s.step(dt);
    const auto e = std::chrono::steady_clock::now();
    s.sample(su, sg, se, sb, tau ? &ss : nullptr);
    const auto f = std::chrono::steady_clock::now();
    for (size_t q = 0; q < px.size(); ++q) px[q] += pv[q] * dt;
    if (timed) tCoupling += std::chrono::duration<double>((b - a) + (f - e)).count();
    return st;
  };
  for (int i = 0; i < warmup; ++i) window(false);
  fluid::StepStats sum;
  long pit = 0, mit = 0;
  // Process CPU time beside the wall time: OpenFOAM's ExecutionTime, which the reference
  // bench quotes, is CPU time, so on a shared core the two are compared CPU to CPU.
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    const auto st = window(true);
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
              "%.3f, coupling %.3f, other %.3f\n",
              1e3 * sum.tAssemble / steps, 1e3 * sum.tMomentum / steps, 1e3 * sum.tPressureBuild / steps,
              1e3 * sum.tPressureSolve / steps, 1e3 * tCoupling / steps,
              ms - 1e3 * (sum.tAssemble + sum.tMomentum + sum.tPressureBuild + sum.tPressureSolve + tCoupling) / steps);
  if (particles > 0) {
    // The last window's samples (what the DEM receives): sums of u, grad p, eps, beta, div tau.
    double sf[5] = {0, 0, 0, 0, 0};
    for (double v : su) sf[0] += v;
    for (double v : sg) sf[1] += v;
    for (double v : se) sf[2] += v;
    for (double v : sb) sf[3] += v;
    for (double v : ss) sf[4] += v;
    std::printf("particles %d, min void fraction %.4f\n", particles, s.minVoidFraction());
    std::printf("sample_fingerprint %.17g %.17g %.17g %.17g %.17g\n", sf[0], sf[1], sf[2], sf[3], sf[4]);
  }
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
