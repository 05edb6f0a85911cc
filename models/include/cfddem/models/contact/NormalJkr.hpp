#pragma once
// Normal slot, jkr: the study's eq. 6 in u = sqrt(a), F = 4 E* a^3/(3 R*) - 4 sqrt(pi gamma
// E*) a^(3/2) (docs/physics.md §1). Variant hysteretic: forms on touching (delta >= 0), holds in
// tension down to the instability -3 a_t^2/R* where it breaks. Variant edem (EDEM 2020): no
// history, the force exists for every delta >= delta_c = a_c^2/R* - sqrt(4 pi gamma a_c/E*) on
// approach and on retreat alike. Both take the stable branch a >= a_t (the largest root of
// delta(a)); with edem the force therefore jumps at delta_c from F(a_stable(delta_c)) = -1.832
// pi gamma R* to zero (delta_c lies 0.35 % above the turning point, see the unit test).
#include <algorithm>
#include <cmath>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// sqrt of the JKR contact radius for overlap delta: Newton on u^4 - c u - R* delta = 0
/// from the previous value `u0` (the contact's history), falling back to the closed form
/// of kernels::jkrContactRadius. Returns a negative value beyond delta_c.
inline double jkrSqrtRadius(const PairParams& p, double delta, double u0) {
  const double P = p.Rs * delta;
  if (u0 > 0) {
    double u = u0;
    for (int it = 0; it < 4; ++it) {
      const double u3 = u * u * u;
      const double gp = 4.0 * u3 - p.jkrC;
      if (!(gp > 0.05 * 4.0 * u3)) break;  // near the turning point: use the closed form
      const double du = (u3 * u - p.jkrC * u - P) / gp;
      u -= du;
      if (std::fabs(du) < 1e-7 * u) return u;  // quadratic convergence: error ~1e-14 u
    }
  }
  const double a = kernels::jkrContactRadius(delta, p.Es, p.Rs, p.gamma);
  return a < 0 ? -1.0 : std::sqrt(a);
}

/// Elastic force `fe` and u = sqrt(a) for overlap delta, given the contact's history `h`
/// (alive flag, previous u); false when there is no contact (not yet formed: delta below
/// p.deltaForm, 0 hysteretic, delta_c edem; or broken below p.deltaBreak). The study's eq. 6
/// (docs/physics.md §1).
inline bool jkrNormal(const PairParams& p, double delta, const ContactHistory& h, double& u, double& fe) {
  if ((h.alive == 0.0 && delta < p.deltaForm) || delta < p.deltaBreak) return false;
  u = p.gamma > 0 ? jkrSqrtRadius(p, delta, h.alive != 0.0 ? h.sqrtRadius : 0.0)
                  : std::sqrt(std::sqrt(p.Rs * std::max(delta, 0.0)));
  if (u < 0 || (p.gamma == 0 && delta <= 0)) return false;
  const double u3 = u * u * u;
  fe = p.fourEOver3R * u3 * u3 - p.fourSqrtPiGammaE * u3;
  return true;
}

}  // namespace cfddem::dem::contact
