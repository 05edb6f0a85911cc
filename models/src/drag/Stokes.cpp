#include "cfddem/models/drag/Stokes.hpp"

#include <cmath>

namespace cfddem::fluid::drag {

double stokes(const Params& p, double, double) { return 3.0 * M_PI * p.mu * p.d; }  // docs/physics.md §2

}  // namespace cfddem::fluid::drag
