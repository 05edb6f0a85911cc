#include "cfddem/models/drag/DiFelice.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid::drag {

// Di Felice (1994), Int. J. Multiphase Flow 20, 153-159 (docs/physics.md §2).
double diFelice(const Params& p, double eps, double slip) {
  const double re = std::max(p.rho * eps * p.d * slip / p.mu, kTinyRe);
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2.0);
  const double l = 1.5 - std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
  // C_D |u-v| stays finite as Re -> 0: (0.63 + 4.8/sqrt(Re))^2 |u-v| ~ 23 mu / (rho eps d).
  const double cdSlip = cd * slip > 0 ? cd * slip : 23.04 * p.mu / (p.rho * eps * p.d);
  return 0.125 * cdSlip * p.rho * M_PI * p.d * p.d * eps * eps * std::pow(eps, -chi);
}

}  // namespace cfddem::fluid::drag
