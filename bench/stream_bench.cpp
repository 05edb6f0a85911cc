// stream_bench: this machine's memory bandwidth, the ceiling every bandwidth-bound phase of
// the fluid step is measured against (docs/benchmarks.md, "Roofline"). STREAM-style kernels
// (McCalpin 1995) over arrays of doubles: copy a[i] = b[i] (16 bytes a value) and triad
// a[i] = b[i] + s c[i] (24 bytes a value), on 1 and 2 threads (OpenMP, static split), each
// the best of `--repeat` passes after one untimed pass; array sizes from L2-resident to
// DRAM-resident, so that the table says which level a working set of that size streams from.
//   stream_bench [--repeat N] [--max-mib M]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

template <class Kernel>
double bestSeconds(int repeat, Kernel&& k) {
  k();  // untimed: pages touched, caches warm
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    k();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 20;
  double maxMiB = 256;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--max-mib") && i + 1 < argc) maxMiB = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: stream_bench [--repeat N] [--max-mib M]\n");
      return 2;
    }
  }
  std::printf("# kernel threads array_MiB GB_per_s (bytes moved / best time; 1 GB = 1e9 B)\n");
  for (double mib = 0.25; mib <= maxMiB; mib *= 4) {
    const size_t n = static_cast<size_t>(mib * 1024 * 1024 / sizeof(double));
    std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
    for (int threads : {1, 2}) {
      const double s = 3.0;
      double* pa = a.data();
      const double* pb = b.data();
      const double* pc = c.data();
      const double copy = bestSeconds(repeat, [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (size_t i = 0; i < n; ++i) pa[i] = pb[i];
      });
      const double triad = bestSeconds(repeat, [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
      });
      std::printf("copy  %d %8.2f %7.1f\n", threads, mib, 16.0 * n / copy * 1e-9);
      std::printf("triad %d %8.2f %7.1f\n", threads, mib, 24.0 * n / triad * 1e-9);
    }
    if (a[n / 2] < 0) std::printf("unreachable\n");  // keeps the kernels
  }
  return 0;
}
