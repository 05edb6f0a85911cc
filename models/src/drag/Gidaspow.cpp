#include "cfddem/models/drag/Gidaspow.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::fluid::drag {

// Gidaspow (1994), Multiphase Flow and Fluidization (docs/physics.md §2).
double gidaspow(const Params& p, double eps, double slip) {
  const double solid = std::max(1.0 - eps, 1e-12);
  const double vp = M_PI / 6.0 * p.d * p.d * p.d;
  double K;
  if (eps < p.k[0]) {
    K = 150.0 * solid * solid * p.mu / (eps * p.d * p.d) + 1.75 * solid * p.rho * slip / p.d;
  } else {
    const double re = p.rho * p.d * slip / p.mu;
    const double ere = eps * re;
    double cdTimesSlip;  // C_D |u - v|, finite as the slip goes to zero
    if (ere < 1000.0)
      cdTimesSlip = 24.0 * p.mu / (eps * p.rho * p.d) * (1.0 + p.k[1] * std::pow(std::max(ere, 0.0), p.k[2]));
    else
      cdTimesSlip = 0.44 * slip;
    K = 0.75 * cdTimesSlip * eps * solid * p.rho * std::pow(eps, -2.65) / p.d;
  }
  return K * vp / solid;
}

}  // namespace cfddem::fluid::drag
