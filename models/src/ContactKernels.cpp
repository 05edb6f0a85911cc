#include "cfddem/models/ContactKernels.hpp"

#include <algorithm>

namespace cfddem::dem::kernels {

double jkrContactRadius(double delta, double Es, double Rs, double gamma) {
  if (gamma <= 0.0) return delta > 0 ? std::sqrt(Rs * delta) : -1.0;
  const double c = 2.0 * Rs * std::sqrt(M_PI * gamma / Es);
  const double P = Rs * delta;       // resolvent y^3 + P y + Q = 0
  const double Q = -0.125 * c * c;
  double y;
  const double disc = 0.25 * Q * Q + P * P * P / 27.0;
  if (disc >= 0.0) {
    const double A = std::cbrt(-0.5 * Q + std::sqrt(disc));
    y = A - P / (3.0 * A);
  } else {
    // Three real roots (P < 0): the largest, trigonometric form.
    const double m = 2.0 * std::sqrt(-P / 3.0);
    const double theta = std::acos(std::clamp(3.0 * Q / (P * m), -1.0, 1.0)) / 3.0;
    y = m * std::cos(theta);
  }
  // Newton polish of the resolvent root (cancellation in Cardano for large P).
  for (int k = 0; k < 2; ++k) {
    const double f = (y * y + P) * y + Q;
    const double fp = 3.0 * y * y + P;
    if (fp > 0) y -= f / fp;
  }
  if (!(y > 0)) return -1.0;
  const double s = std::sqrt(2.0 * y);
  const double rad = 2.0 * c / s - 2.0 * y;
  if (rad < 0.0) {
    // Round-off at the critical overlap itself gives the double root; beyond it, no root.
    if (rad > -1e-9 * (2.0 * y)) return 0.25 * s * s;
    return -1.0;
  }
  double u = 0.5 * (s + std::sqrt(rad));
  // Newton polish on the quartic u^4 - c u - P = 0.
  // (Skipped next to the double root at delta_c, where the derivative vanishes.)
  const double fp = 4.0 * u * u * u - c;
  if (fp > 0.01 * 4.0 * u * u * u) u -= (u * u * u * u - c * u - P) / fp;
  return u * u;
}

}  // namespace cfddem::dem::kernels
