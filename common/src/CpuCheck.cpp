// Built for the baseline instruction set and linked into every target of a build with AVX2
// vectors (CMakeLists.txt, CFDDEM_SIMD): before any other initialiser of the program, a CPU
// without AVX2 gets a message instead of an illegal-instruction crash.
#include <unistd.h>

#include <cstdio>

namespace {
[[gnu::constructor(101)]] void cfddemRequireAvx2() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return;
  std::fputs(
      "cfddem: this program was built with AVX2 vectors (CMake CFDDEM_SIMD=auto or avx2) and this CPU "
      "has no AVX2; rebuild with -DCFDDEM_SIMD=none (the results are the same bits)\n",
      stderr);
  _exit(70);
}
}  // namespace
