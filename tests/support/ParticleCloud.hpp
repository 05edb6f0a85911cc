#pragma once
// A seeded cloud of 1-micron particles in the study's box (20 x 20 x 60 um, the grain at
// z = 30 um), moving downstream, for driving the fluid solver without a DEM
// (test_fluid_threads, tsan_fluid_threads). Header-only: the ThreadSanitizer sub-build
// links no test support library.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace cfddem::test {

struct ParticleCloud {
  std::vector<uint64_t> ids;
  std::vector<double> x, v, r, drag;  // 3N, 3N, N, 3N

  ParticleCloud(size_t n, unsigned seed) : ids(n), x(3 * n), v(3 * n), r(n, 0.5e-6), drag(3 * n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(1e-6, 19e-6), uz(2e-6, 26e-6), uv(-0.05, 0.05);
    for (size_t q = 0; q < n; ++q) {
      ids[q] = q + 1;
      x[3 * q] = ux(rng);
      x[3 * q + 1] = ux(rng);
      x[3 * q + 2] = uz(rng);
      v[3 * q] = uv(rng);
      v[3 * q + 1] = uv(rng);
      v[3 * q + 2] = 0.5 + uv(rng);
      for (int d = 0; d < 3; ++d) drag[3 * q + d] = 1e-9 * uv(rng);
    }
  }
  size_t size() const { return ids.size(); }
  /// Moves every particle by its velocity times `time` (a visible move per fluid step).
  void move(double time) {
    for (size_t q = 0; q < x.size(); ++q) x[q] += time * v[q];
  }
};

}  // namespace cfddem::test
