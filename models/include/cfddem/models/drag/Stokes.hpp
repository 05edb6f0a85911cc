#pragma once
#include "cfddem/models/drag/DragLaw.hpp"

namespace cfddem::fluid::drag {

/// Stokes (1851): beta = 3 pi mu d, independent of eps and slip. No parameters.
double stokes(const Params& p, double eps, double slip);

}  // namespace cfddem::fluid::drag
