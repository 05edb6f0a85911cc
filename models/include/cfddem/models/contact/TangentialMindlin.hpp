#pragma once
// Tangential slot, mindlin: no-slip spring S_t = 8 G* sqrt(R* delta+) on the accumulated
// tangential displacement, damped by the damping slot, Coulomb cap mu_s F_load (docs/physics.md §1).
#include <cmath>

#include "cfddem/models/ContactTypes.hpp"
#include "cfddem/models/contact/DampingHertzMindlin.hpp"

namespace cfddem::dem::contact {

/// Tangential force on i for the tangential relative velocity vt at overlap delta, with the
/// spring `s` of the contact history (updated: rotated into the tangent plane of n, advanced
/// by dt vt, and after a slip reset to the spring that gives the capped force).
/// `damped`: the damping slot is hertz_mindlin. `load`: F_load of the sliding_load measure (contact::contactLoad).
inline Vec3 mindlinTangential(const PairParams& p, const Vec3& n, const Vec3& vt, double delta, double dt,
                              double load, bool damped, Vec3& spring) {
  Vec3 s = projectKeepingLength(spring, n) + dt * vt;
  const double q2 = delta > 0 ? std::sqrt(p.Rs * delta) : 0.0;  // sqrt(R* delta+)
  const double st = 8.0 * p.Gs * q2;
  const double etat = damped ? hertzMindlinTangentialDamping(p, q2) : 0.0;
  Vec3 ft = (-st) * s - etat * vt;
  const double limit = p.muS * load;
  const double ft2 = norm2(ft);
  if (ft2 > limit * limit) {
    ft = (limit / std::sqrt(ft2)) * ft;
    s = st > 0 ? (-1.0 / st) * (ft + etat * vt) : Vec3{};
  }
  spring = s;
  return ft;
}

}  // namespace cfddem::dem::contact
