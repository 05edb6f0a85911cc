#include "cfddem/models/drag/Beetstra.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid::drag {

// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53, 489, eq. for F(phi, Re) (Beetstra.hpp).
double beetstra(const Params& p, double eps, double slip) {
  const double phi = std::max(1.0 - eps, 0.0);  // a kernel average may exceed 1 by round-off
  const double re = std::max(p.rho * eps * p.d * slip / p.mu, kTinyRe);  // Re -> 0 is the viscous limit
  const double e2 = eps * eps;
  const double viscous = 10.0 * phi / e2 + e2 * (1.0 + 1.5 * std::sqrt(phi));
  const double inertial = 0.413 * re / (24.0 * e2) * (1.0 / eps + 3.0 * phi * eps + 8.4 * std::pow(re, -0.343)) /
                          (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -0.5 * (1.0 + 4.0 * phi)));
  return 3.0 * M_PI * p.mu * p.d * eps * (viscous + inertial);
}

}  // namespace cfddem::fluid::drag
