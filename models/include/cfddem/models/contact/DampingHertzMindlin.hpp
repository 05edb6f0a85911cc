#pragma once
// Damping slot, hertz_mindlin: F_nd = -eta_n v_n with eta_n = -2 sqrt(5/6) beta sqrt(S_n m*),
// S_n = 2 E* a, and the tangential counterpart with S_t = 8 G* sqrt(R* delta) (docs/physics.md §1);
// never clamped.
#include <cmath>

#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// Normal damping force (added to the elastic force, positive = repulsive) for u = sqrt(a)
/// and approach speed vn: eta_n v_n with eta_n = p.etaNPerU u (docs/physics.md §1).
inline double hertzMindlinNormalDamping(const PairParams& p, double u, double vn) { return p.etaNPerU * u * vn; }

/// Tangential damping coefficient eta_t = -2 sqrt(5/6) beta sqrt(S_t m*) for q2 = sqrt(R* delta+):
/// p.etaTPerQ q2^(1/2) (docs/physics.md §1).
inline double hertzMindlinTangentialDamping(const PairParams& p, double q2) { return p.etaTPerQ * std::sqrt(q2); }

}  // namespace cfddem::dem::contact
