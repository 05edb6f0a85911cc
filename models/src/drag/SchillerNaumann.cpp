#include "cfddem/models/drag/SchillerNaumann.hpp"

#include <cmath>

namespace cfddem::fluid::drag {

// The study's eqs. 10-11 (docs/physics.md §2).
double schillerNaumann(const Params& p, double eps, double slip) {
  const double re = p.rho * eps * p.d * slip / p.mu;
  const double area = 0.25 * M_PI * p.d * p.d;
  if (re < kTinyRe) return 0.5 * 24.0 * p.mu / (p.rho * eps * p.d) * p.rho * area;  // Stokes limit: 3 pi mu d / eps
  const double cd = re <= 1000.0 ? 24.0 / re * (1.0 + p.k[0] * std::pow(re, p.k[1])) : 0.44;
  return 0.5 * cd * p.rho * area * slip;
}

}  // namespace cfddem::fluid::drag
