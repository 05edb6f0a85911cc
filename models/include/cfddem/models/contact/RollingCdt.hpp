#pragma once
// Rolling slot, cdt: EDEM's directional constant torque per body, M_i = -mu_r F_load R_i
// w_i/|w_i| (the study's eq. 16). The contact only yields the magnitude; the integrator
// applies it against the body's own spin and keeps it from reversing the rotation.
#include "cfddem/models/ContactTypes.hpp"

namespace cfddem::dem::contact {

/// Magnitude mu_r F_load R_i of the rolling resistance on a body whose centre lies `d` from
/// the contact point (the study's eq. 16).
inline double cdtRollingResistance(const PairParams& p, double load, double d) { return p.muR * load * d; }

}  // namespace cfddem::dem::contact
