#pragma once
// Rolling slot, epsd: elastic-plastic spring-dashpot (Ai et al. 2011). An incremental
// spring torque on the relative rolling rotation, M_k = M_(k-1) - k_r dt w_r, capped at
// mu_r R* F_load, with k_r = 2.25 k_n mu_r^2 R*^2 (k_n = 2 E* a); while elastic a viscous
// damper -C_r w_r, C_r = eta_r 2 sqrt(I_r k_r), acts as well.
#include <cmath>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// Rolling stiffness k_r = 2.25 k_n mu_r^2 R*^2 with k_n = 2 E* a (Ai et al. 2011).
inline double epsdRollingStiffness(const PairParams& p, double a) {
  const double kn = 2.0 * p.Es * a;
  return 2.25 * kn * p.muR * p.muR * p.Rs * p.Rs;
}

/// The spring torque after one step: the previous one rotated into the tangent plane of n,
/// minus k_r dt w_r, capped at `limit` (= mu_r R* F_load); `plastic` tells whether the cap
/// acted (Ai et al. 2011). Shared by epsd and epsd2.
inline Vec3 epsdSpringTorque(const Vec3& previous, const Vec3& n, const Vec3& wr, double kr, double dt, double limit,
                             bool& plastic) {
  Vec3 m = projectKeepingLength(previous, n) - (kr * dt) * wr;
  const double m2 = norm2(m);
  plastic = false;
  if (m2 > limit * limit) {
    m = (limit / std::sqrt(m2)) * m;
    plastic = true;
  }
  return m;
}

/// Damper coefficient C_r = eta_r 2 sqrt(I_r k_r), I_r the reduced moment of inertia of the
/// two bodies about the contact point (I + m d^2 each; Ai et al. 2011).
inline double epsdDamperCoefficient(const PairParams& p, double di, double dj, double kr) {
  const double Ai = p.Ii + p.mi * di * di;
  const double Aj = p.Ij > 0 ? p.Ij + p.mj * dj * dj : 0.0;
  const double Ir = Aj > 0 ? Ai * Aj / (Ai + Aj) : Ai;
  return p.rollDamping * 2.0 * std::sqrt(Ir * kr);
}

}  // namespace cfddem::dem::contact
