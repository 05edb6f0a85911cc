#pragma once
// Rolling slot, cdt_relative: constant torque on the relative rolling spin,
// M = -mu_r F_load R* w_r/|w_r|, w_r = (w_i - w_j) in the tangent plane (docs/physics.md §1),
// capped at the torque that stops the relative rotation in one step, I_red |w_r| / dt.
#include <algorithm>

#include "ContactTypes.hpp"

namespace cfddem::dem::contact {

/// Torque on i (on j: minus it) for the relative rolling spin wr; false when wr = 0.
inline bool cdtRelativeTorque(const PairParams& p, const Vec3& wr, double load, double dt, Vec3& m) {
  const double wn = norm(wr);
  if (!(wn > 0)) return false;
  const double Ired = p.Ij > 0 ? p.Ii * p.Ij / (p.Ii + p.Ij) : p.Ii;
  const double mag = std::min(p.muR * load * p.Rs, Ired * wn / dt);
  m = (-mag / wn) * wr;
  return true;
}

}  // namespace cfddem::dem::contact
