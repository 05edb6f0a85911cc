#pragma once
// Rolling slot, cdt_relative: constant torque on the relative rolling spin,
// M = -mu_r F_load R* w_r/|w_r|, w_r = (w_i - w_j) in the tangent plane (docs/physics.md §1).
// Applied like cdt, as a friction impulse after the kick, so that it can stop the relative
// rotation but never reverse it: a pair at rest under a torque below the limit stays at rest
// (a torque capped per step at I_red |w_r| / dt, evaluated before the other torques act,
// lets the pair creep at w_r = T dt / I_red under a constant torque T).
#include <algorithm>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// The limit mu_r F_load R* of the relative rolling torque (N m).
inline double cdtRelativeLimit(const PairParams& p, double load) { return p.muR * load * p.Rs; }

/// Angular impulse magnitude (N m s) that the limit `limit` applies over a kick of length h
/// against the relative rolling spin of magnitude wn, for reduced inertia Ired = Ii Ij/(Ii+Ij)
/// (Ii alone against a fixed partner): h limit, or what stops the relative spin exactly
/// (Ired wn) when that is less, or when the spin left would be below restThreshold.
inline double cdtRelativeImpulse(double limit, double Ired, double wn, double h, double restThreshold) {
  const double stop = Ired * wn;
  const double cap = h * limit;
  if (stop <= cap || wn - cap / Ired < restThreshold) return stop;
  return cap;
}

}  // namespace cfddem::dem::contact
