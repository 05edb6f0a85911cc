#pragma once
// The load F_load that multiplies mu_r in the rolling limit and mu_s in the Coulomb cap, as a
// named choice per limit (docs/physics.md §1, "Load measure in the friction and rolling
// limits"): net |F_n| (EDEM's rolling friction), repulsive 4 E* a^3/(3 R*) (EDEM's JKR sliding
// friction, LIGGGHTS' cdt), pulloff_offset |F_JKR + 2 F_pulloff| (Thornton, LAMMPS' JKR).
#include <cmath>

#include "cfddem/models/ContactRegistry.hpp"
#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// F_load for the elastic force `fe` (JKR or Hertz), the total normal force `fn` (elastic +
/// damping) and the contact radius `a` (docs/physics.md §1). For Hertz (a^2 = R* delta) the
/// repulsive part 4 E* a^3/(3 R*) is the Hertz force itself; pulloff is 0 there.
inline double contactLoad(LoadMeasure m, const PairParams& p, double fe, double fn, double a) {
  switch (m) {
    case LoadMeasure::Net: return std::fabs(fn);
    case LoadMeasure::Repulsive: return p.fourEOver3R * a * a * a;
    case LoadMeasure::PulloffOffset: return std::fabs(fe + 2.0 * p.pulloff);
  }
  return 0.0;
}

}  // namespace cfddem::dem::contact
