#pragma once
// Lubrication slot, reynolds: the squeeze film between two surfaces approaching (or parting)
// through the liquid (docs/physics.md §1, "Lubrication"). At the gap h between the surfaces
// the film resists the normal relative velocity v_n with
//   F = -6 pi mu R*^2 v_n / h   (Reynolds lubrication, Brenner 1961 to leading order in h/R*;
//                                R* the reduced radius, the particle's radius against a plane),
// regularised at the roughness h_min (h -> max(h, h_min)) and acting only for 0 < h <= h_max,
// so that it neither acts in contact (the contact law does) nor counts again the unresolved
// drag that the fluid already gives a particle farther out. As h -> h_min the film is stiff
// (its relaxation time m* h / (6 pi mu R*^2) falls below the DEM step), so it is integrated
// implicitly in the normal relative velocity: after the kick with every other force, each
// film pair's v_n is set to v_n / (1 + z), z = beta dt / m*, beta = 6 pi mu R*^2 / h, by an
// equal and opposite impulse on its two bodies. That is implicit Euler of
// m* dv_n/dt = F_other - beta v_n: stable for any h_min, and a sphere driven by a constant F
// reaches the exact terminal velocity F / beta.
#include <algorithm>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// The film's drag coefficient beta = 6 pi mu R*^2 / max(h, h_min) (kg/s) at the surface gap
/// `gap`; 0 outside 0 < gap <= h_max or without lubrication (p.lubCoeff = 0).
inline double lubricationCoefficient(const PairParams& p, double gap) {
  if (!(gap > 0) || gap > p.lubMaxGap || p.lubCoeff == 0.0) return 0.0;
  return p.lubCoeff / std::max(gap, p.lubMinGap);
}

/// The impulse along n on body i (on j: minus it) that takes the normal relative velocity vn
/// of a pair of reduced mass mStar to vn / (1 + z), z = h beta / mStar, over a kick of length h.
inline double lubricationImpulse(double mStar, double beta, double vn, double h) {
  const double z = h * beta / mStar;
  return -mStar * vn * z / (1.0 + z);
}

}  // namespace cfddem::dem::contact
