#pragma once
// Rolling slot, epsd2 (LIGGGHTS): the epsd spring with k_r = k_t R*^2, k_t = 8 G* sqrt(R*
// delta) the Mindlin tangential stiffness, and no damper.
#include "cfddem/models/ContactKernels.hpp"
#include "cfddem/models/ContactTypes.hpp"
#include "cfddem/models/contact/RollingEpsd.hpp"

namespace cfddem::dem::contact {

/// Rolling stiffness k_r = k_t R*^2 (LIGGGHTS epsd2).
inline double epsd2RollingStiffness(const PairParams& p, double delta) {
  return kernels::tangentialStiffness(p.Gs, p.Rs, delta) * p.Rs * p.Rs;
}

}  // namespace cfddem::dem::contact
