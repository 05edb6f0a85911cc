#include "cfddem/fluid/ImmersedGrains.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid {

namespace {
/// Smallest t in (0, 1] where the segment a + t (b - a) enters the sphere (a outside), 2 when
/// it does not: the smaller root of |a + t (b - a) - c|^2 = r^2.
double segmentEntry(const std::array<double, 3>& a, const std::array<double, 3>& b, const Sphere& s) {
  double d[3], f[3];
  for (int q = 0; q < 3; ++q) {
    d[q] = b[q] - a[q];
    f[q] = a[q] - s.c[q];
  }
  const double A = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double B = 2 * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
  const double C = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - s.r * s.r;
  const double disc = B * B - 4 * A * C;
  if (disc < 0 || A == 0) return 2.0;
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  return t > 0 ? t : 2.0;
}
}  // namespace

bool ImmersedGrains::inside(const std::array<double, 3>& x) const {
  for (const Sphere& s : spheres_) {
    const double dx = x[0] - s.c[0], dy = x[1] - s.c[1], dz = x[2] - s.c[2];
    if (dx * dx + dy * dy + dz * dz < s.r * s.r) return true;
  }
  return false;
}

double ImmersedGrains::entryFraction(const std::array<double, 3>& a, const std::array<double, 3>& b) const {
  double theta = 1.0;
  for (const Sphere& sp : spheres_) theta = std::min(theta, segmentEntry(a, b, sp));
  return theta;
}

}  // namespace cfddem::fluid
