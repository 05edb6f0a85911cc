#pragma once
// Normal slot, hertz: F = 4/3 E* sqrt(R*) delta^(3/2) (docs/physics.md §1), no tension.
#include <cmath>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// Elastic force `fe` and u = sqrt(a), a = sqrt(R* delta) the contact radius, for overlap
/// delta; false when the spheres do not touch. fe = 4/3 E* a delta (docs/physics.md §1).
inline bool hertzNormal(const PairParams& p, double delta, double& u, double& fe) {
  if (delta <= 0) return false;
  const double a = std::sqrt(p.Rs * delta);
  u = std::sqrt(a);
  fe = 4.0 / 3.0 * p.Es * a * delta;
  return true;
}

}  // namespace cfddem::dem::contact
